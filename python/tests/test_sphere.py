"""The 3-DOF case from a mesh: Python against `aag sphere`."""

import json

import numpy as np

import aag


def test_sphere_run_equals_the_cli(cli, tmp_path):
    out = tmp_path / "sphere"
    cli("sphere", "builtin", "--frequency", 4, "--noise", "0,10,20", "--seed", 5, "--out", out)
    calls = []
    result = aag.sphere("builtin", frequency=4, noise=[0, 10, 20], seed=5, progress=lambda d, t: calls.append(d))
    files = result.files()
    assert sorted(files) == sorted(
        ["features.json", "table3.json"] + [f"{k}_{n}.json" for k in ("noise", "aag") for n in (0, 10, 20)]
    )
    for name, text in files.items():
        assert text == (out / name).read_text(), name
    assert sorted(calls) == [1, 2, 3]
    assert [r.noise for r in result.runs] == [0, 10, 20]
    table = json.loads((out / "table3.json").read_text())
    assert result.table() == table["columns"]
    assert result.to_dict() == table and result.to_json() == (out / "table3.json").read_text()
    run = json.loads(result.runs[1].to_json())
    assert run["aag"] == json.loads((out / "aag_10.json").read_text())
    assert run == result.runs[1].to_dict()


def test_sphere_from_a_mesh_file(cli, tmp_path):
    cube = tmp_path / "cube.off"
    cube.write_text(
        "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
        "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n"
    )
    out = tmp_path / "out"
    cli("sphere", cube, "--frequency", 3, "--noise", "0,5", "--out", out)
    result = aag.sphere(cube, frequency=3, noise=[0, 5])
    assert result.files()["aag_5.json"] == (out / "aag_5.json").read_text()
    f = result.features
    assert f.object == "cube" and f.frequency == 3
    assert f.directions.shape == (92, 3)
    assert np.allclose(np.linalg.norm(f.directions, axis=1), 1.0)
    # From any site a cube shows 1 to 3 faces.
    faces = f.labels[:, f.features.index("f")]
    assert faces.min() >= 1 and faces.max() <= 3


def test_sphere_potts_matches_the_runs_baseline():
    result = aag.sphere(frequency=4, noise=[20], seed=2)
    run = result.runs[0]
    a = run.aag
    potts = aag.potts_sphere(a.raw, 4)
    truth_idx = [
        int(np.flatnonzero((a.classes == row).all(axis=1))[0]) if (a.classes == row).all(axis=1).any() else -2
        for row in result.features.labels
    ]
    acc = aag.site_accuracy(potts, np.array(truth_idx))
    assert abs(acc - run.column["potts_accuracy"]) < 1e-9
