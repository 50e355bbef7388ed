"""The builder from NumPy arrays and from labels files, against `aag build`."""

import json

import numpy as np
import pytest

import aag

FIXTURES = ["fixtures/labels/sim_0.json", "fixtures/labels/sim_1.json"]


def cli_build(cli, root, tmp_path, *flags):
    out = tmp_path / "cli"
    cli("build", *[root / f for f in FIXTURES], "--out", out, "--no-report", *flags)
    return out


def test_build_of_the_fixtures_equals_the_cli_byte_for_byte(cli, root, tmp_path):
    out = cli_build(cli, root, tmp_path)
    objects = aag.read_model_base([root / f for f in FIXTURES])
    result = aag.build(objects)
    files = result.files()
    assert sorted(files) == ["sim_0.aag.json", "sim_1.aag.json", "summary.json"]
    for name, text in files.items():
        assert text == (out / name).read_text(), name
    assert result["sim_0"].to_json() == (out / "sim_0.aag.json").read_text()


def test_build_from_numpy_arrays_equals_the_cli(cli, root, tmp_path):
    out = cli_build(cli, root, tmp_path)
    objects = aag.read_model_base([root / f for f in FIXTURES])
    labels = {o.object: o.labels for o in objects}
    missing = {o.object: o.missing for o in objects}
    truth = {o.object: o.truth for o in objects}
    result = aag.build_arrays(labels, objects[0].features, missing=missing, truth=truth)
    for name, text in result.files().items():
        assert text == (out / name).read_text(), name


def test_builder_parameters_are_the_cli_flags(cli, root, tmp_path):
    out = cli_build(cli, root, tmp_path, "--theta-min", "6", "--theta-p", "10", "--t2", "0.7")
    objects = aag.read_model_base([root / f for f in FIXTURES])
    result = aag.build(objects, config={"theta_min": 6, "theta_p": 10, "t2": 0.7})
    assert result["sim_1"].to_json() == (out / "sim_1.aag.json").read_text()
    default = aag.build(objects)
    assert default["sim_1"].to_json() != result["sim_1"].to_json()


def test_short_anchors_key_is_the_cli_flag(cli, root, tmp_path):
    out = cli_build(cli, root, tmp_path, "--theta-min", "2", "--short-anchors", "object-valid-class")
    objects = aag.read_model_base([root / f for f in FIXTURES])
    result = aag.build(objects, config={"theta_min": 2, "short_anchors": "object-valid-class"})
    assert result["sim_1"].to_json() == (out / "sim_1.aag.json").read_text()


def test_a_config_in_part_keeps_the_other_defaults(cli, root, tmp_path):
    # `{}` is None (the CLI without flags: short anchors `object-valid-class`
    # where Θmin's floor binds); an absolute Θmin without `short_anchors` is
    # `--theta-min` alone (the paper's rule, short anchors off).
    # 38 sites: Θmin's floor binds, so the short-anchor rule is in force.
    short = {"a": np.array([1, 1, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 0, 0, 0, 0, 0, 0, 0,
                            3, 3, 0, 0, 0, 0, 0, 1, 1, 1, 1, 3, 3, 3, 3, 3, 1, 1, 1]).reshape(-1, 1)}
    none = aag.build_arrays(short, ["x"])["a"].to_json()
    assert aag.build_arrays(short, ["x"], config={})["a"].to_json() == none
    assert aag.build_arrays(short, ["x"], config={"short_anchors": "off"})["a"].to_json() != none
    objects = aag.read_model_base([root / f for f in FIXTURES])
    default = aag.build(objects)
    plain = cli_build(cli, root, tmp_path)
    assert default["sim_1"].to_json() == (plain / "sim_1.aag.json").read_text()
    with_anchors = aag.build(objects, config={"theta_min": 2, "short_anchors": "object-valid-class"})
    paper = aag.build(objects, config={"theta_min": 2})
    assert paper["sim_1"].to_json() != with_anchors["sim_1"].to_json()
    assert paper["sim_1"].to_json() == aag.build(objects, config={"theta_min": 2, "short_anchors": "off"})["sim_1"].to_json()


def test_results_are_numpy_arrays_in_the_library_terms(root):
    objects = aag.read_model_base([root / f for f in FIXTURES])
    result = aag.build(objects)
    a = result["sim_0"]
    g = len(a)
    assert g == 200
    k = result.classes.shape[0]
    assert result.classes.shape == (k, 3)
    assert a.labels.shape == (g,) and a.labels.dtype == np.int64
    assert a.labels.min() >= 0 and a.labels.max() < k
    # Cleaned labels are the rows of `classes`, and equal label_vectors.
    assert np.array_equal(result.classes[a.labels], a.label_vectors)
    raw_ok = a.raw >= 0
    assert np.array_equal(result.classes[a.raw[raw_ok]], a.raw_vectors[raw_ok])
    # Aspects tile the circle: (start, extent, class) rows.
    assert a.aspects.shape[1] == 3
    assert a.aspects[:, 1].sum() == g
    sites = np.concatenate(a.aspect_sites)
    assert sorted(sites.tolist()) == list(range(g))
    for (start, extent, cls), s in zip(a.aspects, a.aspect_sites):
        assert np.all(a.labels[s] == cls)
    # The ASSOC_TABLE is K×K and counts each site at most once.
    assert result.assoc.shape == (k, k)
    total_sites = sum(len(o) for o in result)
    assert result.assoc.sum() <= total_sites
    p = result.assoc_probability()
    rows = result.assoc.sum(axis=1) > 0
    assert np.allclose(p[rows].sum(axis=1), 1.0)
    # Census per site agrees with the counts.
    per_site = a.census_per_site
    assert [int((per_site == t).sum()) for t in range(1, 6)] == a.census["counts"]
    # Metrics as in the document.
    doc = json.loads(a.to_json())
    assert a.metrics == doc["metrics"]
    assert result.metrics == result.summary()["model_base"]
    assert a.links.shape[1] == 3


def test_round_trip_numpy_to_aag_to_json_to_aag(tmp_path):
    rng = np.random.default_rng(7)
    g = 120
    true = np.repeat(np.array([[1, 0, 2], [2, 1, 0], [0, 3, 1], [1, 1, 1]]), g // 4, axis=0)
    noisy = true.copy()
    flip = rng.choice(g, 12, replace=False)
    noisy[flip, 0] += 1
    missing = np.zeros(g, dtype=bool)
    missing[[5, 77]] = True
    built = aag.build_arrays(
        {"toy": noisy}, ["h", "v", "c"], missing={"toy": missing}, truth={"toy": true}
    )
    first = built["toy"]
    assert first.missing.tolist() == missing.tolist()
    assert set(first.filled.tolist()) == {5, 77}
    path = tmp_path / "toy.aag.json"
    first.save(path)
    again = aag.read_aag(path)
    assert again.to_json() == first.to_json()
    for field in ("labels", "raw", "aspects", "assoc", "classes", "label_vectors", "truth", "links"):
        assert np.array_equal(getattr(again, field), getattr(first, field)), field
    assert again.census_per_site is None  # a file keeps only the counts
    rebuilt = aag.build([again.raw_aspect_data()])
    assert rebuilt["toy"].to_json() == first.to_json()
    assert aag.loads_aag(first.to_json()).to_dict() == first.to_dict()


def test_masked_arrays_mark_missing_views():
    labels = np.tile(np.array([[1, 2]]), (40, 1))
    labels[20:, 0] = 3
    masked = np.ma.masked_array(labels, mask=np.zeros_like(labels, dtype=bool))
    masked[7, 1] = np.ma.masked
    raw = aag.RawAspectData("m", masked, ["h", "v"])
    assert raw.missing.nonzero()[0].tolist() == [7]
    assert json.loads(raw.to_json())["sites"][7] is None


def test_labels_documents_round_trip(root, tmp_path):
    [raw] = aag.read_labels(root / FIXTURES[0])
    again = aag.loads_labels(raw.to_json())[0]
    assert again == raw
    p = tmp_path / "x.json"
    raw.save(p)
    assert aag.read_labels(p)[0] == raw


def test_the_sphere_builds_from_arrays_as_the_cli_builds_it(cli, tmp_path):
    clean = aag.sphere_features(frequency=3)
    assert len(clean) == 10 * 9 + 2
    path = tmp_path / "lblock.json"
    clean.save(path)
    cli("build", path, "--out", tmp_path / "out", "--no-report")
    again = aag.RawAspectData(
        clean.object, clean.labels, clean.features, frequency=3, directions=clean.directions, truth=clean.truth
    )
    built = aag.build([again])
    a = built[0]
    assert a.to_json() == (tmp_path / "out" / "lblock.aag.json").read_text()
    assert a.topology == {"kind": "geodesic", "frequency": 3}
    # The aspects partition the sphere's sites.
    assert sorted(np.concatenate(a.aspect_sites).tolist()) == list(range(len(clean)))
    assert a.aspects[:, 1].sum() == len(clean)
