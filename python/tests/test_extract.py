"""Rendering and extraction from NumPy images, against `aag synth` and
`aag extract` on the same views."""

import json

import numpy as np
import pytest

import aag

STEPS = 6
SIZE = (96, 72)


@pytest.fixture(scope="module")
def synth_folder(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("synth")
    cli("synth", "O1", "--steps", STEPS, "--size", f"{SIZE[0]}x{SIZE[1]}", "--seed", 3, "--out", out)
    return out


@pytest.fixture(scope="module")
def rendered():
    return aag.render(["O1"], steps=STEPS, size=SIZE, seed=3)


def test_render_gives_the_cli_pixels_and_truth(synth_folder, rendered):
    views = rendered.images["O1"]
    assert views.shape == (STEPS, SIZE[1], SIZE[0], 3) and views.dtype == np.uint8
    for s in range(STEPS):
        png = aag.read_image(synth_folder / "O1" / f"img_{s:03d}.png")
        assert np.array_equal(png, views[s]), s
    [truth] = aag.read_labels(synth_folder / "O1" / "truth.json")
    ours = rendered.truth["O1"]
    assert np.array_equal(ours.truth, truth.truth)
    assert np.array_equal(ours.labels, truth.labels)
    assert ours.features == ["h", "v", "r"] == truth.features
    d = rendered.to_dict()
    assert d["model_base"] == "polyhedra" and d["objects"] == ["O1"]
    assert d["truth"]["O1"]["truth"] == truth.to_dict()["truth"]
    assert json.loads(rendered.to_json()) == d


def test_extraction_of_arrays_equals_aag_extract(cli, synth_folder, rendered, tmp_path):
    out = tmp_path / "O1.json"
    cli("extract", synth_folder / "O1", "--features", "hvr", "--out", out)
    [expected] = aag.read_labels(out)
    calls = []
    got = aag.extract_images(rendered.images["O1"], "hvr", object="O1", progress=lambda d, t: calls.append((d, t)))
    assert np.array_equal(got.labels, expected.labels)
    assert got.missing.tolist() == expected.missing.tolist()
    assert sorted(calls) == [(k, STEPS) for k in range(1, STEPS + 1)]
    one = aag.extract_image(rendered.images["O1"][2], "hvr")
    assert one.tolist() == expected.labels[2].tolist()
    # A config given in part (top level or nested) keeps the other defaults.
    for config in ({}, {"tuning": {}}):
        part = aag.extract_image(rendered.images["O1"][2], "hvr", config=config)
        assert part.tolist() == one.tolist(), config


def test_extract_folder_equals_aag_extract(cli, synth_folder, tmp_path):
    out = tmp_path / "O1.json"
    truth = synth_folder / "O1" / "truth.json"
    cli("extract", synth_folder / "O1", "--features", "hvr", "--truth", truth, "--out", out)
    calls = []
    got = aag.extract_folder(synth_folder / "O1", "hvr", truth=truth, progress=lambda d, t: calls.append((d, t)))
    assert got.to_json() == out.read_text()
    assert got.object == "O1"
    assert sorted(calls) == [(k, STEPS) for k in range(1, STEPS + 1)]


def test_extract_folder_skips_or_names_a_corrupt_image(cli, synth_folder, tmp_path):
    import shutil

    folder = tmp_path / "O1"
    shutil.copytree(synth_folder / "O1", folder)
    (folder / "img_003.png").write_bytes(b"not a png")
    with pytest.raises(aag.AagValueError, match="img_003.png"):
        aag.extract_folder(folder, "hvr")
    out = tmp_path / "skip.json"
    cli("extract", folder, "--features", "hvr", "--skip-unreadable", "--out", out)
    got = aag.extract_folder(folder, "hvr", skip_unreadable=True)
    assert got.missing.nonzero()[0].tolist() == [3]
    assert got.to_json() == out.read_text()


def test_channel_order_bgr_is_opencvs(rendered):
    rgb = rendered.images["O1"][1]
    bgr = np.ascontiguousarray(rgb[..., ::-1])
    a = aag.extract_image(rgb, "hvr")
    b = aag.extract_image(bgr, "hvr", channel_order="bgr")
    assert a.tolist() == b.tolist()
    # A non-contiguous view is read as well (NumPy strides).
    c = aag.extract_image(rgb[..., ::-1], "hvr", channel_order="bgr")
    assert c.tolist() == a.tolist()


def test_grey_views_count_features():
    img = np.full((80, 100), 30, dtype=np.uint8)
    img[20:60, 30:70] = 200  # a bright square: 2 horizontal, 2 vertical lines
    v = aag.extract_image(img, "hv")
    assert v.tolist() == [2, 2]
    rgba = np.dstack([img, img, img, np.full_like(img, 255)])
    assert aag.extract_image(rgba, "hv").tolist() == [2, 2]


def test_a_progress_callback_that_raises_is_reported(rendered):
    def boom(done, total):
        raise RuntimeError("stop")

    with pytest.raises(RuntimeError, match="stop"):
        aag.extract_images(rendered.images["O1"], "hvr", progress=boom)
