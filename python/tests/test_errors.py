"""Bad input raises aag.AagValueError (a ValueError) naming the field, the
file or the parameter; dtype and shape errors say what was expected."""

import numpy as np
import pytest

import aag
from aag import AagError, AagValueError


def labels(g=40):
    x = np.zeros((g, 3), dtype=np.int64)
    x[g // 2 :, 0] = 2
    return x


def raises(fn, *words):
    with pytest.raises(AagValueError) as e:
        fn()
    msg = str(e.value)
    for w in words:
        assert w in msg, (w, msg)
    assert isinstance(e.value, ValueError) and isinstance(e.value, AagError)
    return e.value


def test_float_labels_name_the_dtype():
    e = raises(lambda: aag.RawAspectData("a", labels().astype(float), ["h", "v", "c"]), "labels", "float64", "integer")
    assert e.field == "labels"


def test_labels_of_the_wrong_shape():
    raises(lambda: aag.RawAspectData("a", np.zeros(40, dtype=int), ["h", "v", "c"]), "labels", "(40,)", "expected 2")
    raises(lambda: aag.RawAspectData("a", labels(), ["h", "v"]), "labels", "3 column(s)", "2 feature name(s)")


def test_negative_and_huge_features_name_the_site():
    x = labels()
    x[17, 2] = -1
    e = raises(lambda: aag.RawAspectData("a", x, ["h", "v", "c"]), "labels[17][2]", "negative feature: -1")
    assert e.field == "labels[17][2]"
    y = labels().astype(np.uint64)
    y[3, 0] = 2**63 + 5
    raises(lambda: aag.RawAspectData("a", y, ["h", "v", "c"]), "labels[3][0]")


def test_missing_masks_are_checked():
    raises(lambda: aag.RawAspectData("a", labels(), ["h", "v", "c"], missing=np.zeros(39, dtype=bool)), "missing", "39")
    raises(lambda: aag.RawAspectData("a", labels(), ["h", "v", "c"], missing=np.zeros(40)), "missing", "bool")
    raises(
        lambda: aag.RawAspectData("a", labels(), ["h", "v", "c"], missing=np.ones(40, dtype=bool)),
        "observed",
    )


def test_model_base_rules():
    a = aag.RawAspectData("a", labels(), ["h", "v", "c"])
    b = aag.RawAspectData("a", labels(), ["h", "v", "c"])
    c = aag.RawAspectData("c", labels(), ["h", "v", "r"])
    raises(lambda: aag.build([a, b]), "appears twice")
    raises(lambda: aag.build([a, c]), "features")
    raises(lambda: aag.build([]), "at least one object")


def test_builder_parameters_name_the_key_and_symbol():
    a = aag.RawAspectData("a", labels(), ["h", "v", "c"])
    e = raises(lambda: aag.build([a], config={"theta_min": 5, "theta_p": 2}), "theta_p", "Θp")
    assert e.field == "theta_p"
    raises(lambda: aag.build([a], config={"t1": 1.5}), "t1", "T1")
    raises(lambda: aag.build([a], config={"thetamin": 3}), "config.thetamin", "unknown parameter", "theta_min")
    raises(lambda: aag.build([a], config={"theta_min": "four"}), "config")
    raises(lambda: aag.build([a], demerit={"mu": -1}), "demerit.mu")
    raises(lambda: aag.build([a], config={"short_anchors": "sometimes"}), "config.short_anchors", "sometimes", "object-valid-class")


def test_bad_files_name_the_file(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text('{"object": "x", "features": ["h"], "topology": {"kind": "circle", "sites": 2}, "sites": [[1], [-1]]}')
    e = raises(lambda: aag.read_labels(p), "bad.json", "sites[1][0]")
    raises(lambda: aag.read_labels(tmp_path / "none.json"), "none.json")
    p.write_text("{}")
    raises(lambda: aag.read_aag(p), "bad.json", "not an AAG document")
    raises(lambda: aag.loads_aag("[1, 2"), "not an AAG document")


def test_inconsistent_aag_documents_are_refused():
    a = aag.build([aag.RawAspectData("a", labels(), ["h", "v", "c"])])["a"]
    d = a.to_dict()
    d["labels"] = d["labels"][:-1]
    import json

    raises(lambda: aag.loads_aag(json.dumps(d)), "labels", "39 sites")
    d = a.to_dict()
    d["aspects"][0]["class_index"] = 99
    raises(lambda: aag.loads_aag(json.dumps(d)), "aspects[0]")


def test_images_of_the_wrong_dtype_or_shape():
    raises(lambda: aag.extract_image(np.zeros((32, 32), dtype=np.float32)), "image", "float32", "uint8")
    raises(lambda: aag.extract_image(np.zeros((32, 32, 2), dtype=np.uint8)), "image", "(32, 32, 2)")
    raises(lambda: aag.extract_image(np.zeros(32, dtype=np.uint8)), "image", "(32,)")
    raises(lambda: aag.extract_image(np.zeros((32, 32), dtype=np.uint8), "hvx"), "features", "`x`")
    raises(lambda: aag.extract_image(np.zeros((32, 32), dtype=np.uint8), channel_order="rbg"), "channel_order")
    raises(lambda: aag.extract_image(np.zeros((32, 32), dtype=np.uint8), backend="opencv"), "backend")
    raises(lambda: aag.extract_image(np.zeros((32, 32), dtype=np.uint8), roi=(0, 0, 40, 10)), "roi")
    raises(lambda: aag.extract_image(np.zeros((32, 32), dtype=np.uint8), config={"tuning": {"nope": 1}}), "config", "nope")
    raises(
        lambda: aag.extract_images([np.zeros((32, 32), np.uint8), np.zeros((30, 32), np.uint8)]),
        "images[1]",
        "32×30",
    )
    raises(lambda: aag.extract_images([]), "images", "no view")


def test_render_and_sphere_arguments():
    raises(lambda: aag.render(["O1", "plane_1"], steps=2), "objects", "one model base")
    raises(lambda: aag.render("nope", steps=2), "objects", "nope")
    raises(lambda: aag.render("O1", steps=0), "steps")
    raises(lambda: aag.render("O1", steps=1, size=(8, 8)), "size", "16..=8192")
    raises(lambda: aag.render("O1", steps=1, camera="fisheye"), "camera", "fisheye")
    raises(lambda: aag.render("O1", steps=1, camera="perspective", fov=-5), "fov")
    raises(lambda: aag.render("O1", steps=2, noise="loud"), "noise")
    raises(lambda: aag.render("O1", steps=2, noise={"gaussian": 1}), "noise.gaussian", "unknown parameter")
    raises(lambda: aag.sphere(frequency=2, noise=[5, 5]), "noise[1]", "twice")
    raises(lambda: aag.sphere(frequency=2, noise=[101]), "noise[0]")
    raises(lambda: aag.sphere("builtin:teapot", frequency=2), "mesh", "teapot")
    raises(lambda: aag.sphere(frequency=2, omega_min=5, omega_p=2), "omega_p")
    raises(lambda: aag.sphere_features("/nonexistent/x.stl", frequency=2), "x.stl")
    raises(lambda: aag.sphere_features("builtin", frequency=0), "frequency")


def test_bad_meshes_name_the_file(tmp_path):
    p = tmp_path / "broken.off"
    p.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    raises(lambda: aag.sphere_features(p, frequency=2), "broken.off")
    q = tmp_path / "mesh.xyz"
    q.write_text("")
    raises(lambda: aag.sphere_features(q, frequency=2), "mesh.xyz", "unknown mesh format")


def test_baseline_arguments():
    raises(lambda: aag.mode_filter(np.array([0.5, 1.0])), "labels", "integer")
    raises(lambda: aag.mode_filter(np.array([0, -2, 1])), "labels", "-2")
    raises(lambda: aag.mode_filter(np.array([0, 1]), window=0), "window")
    raises(lambda: aag.potts_circle(np.array([0, 1]), lam=float("nan")), "lam")
    raises(lambda: aag.potts_sphere(np.zeros(10, dtype=int), 2), "labels", "42")
    raises(lambda: aag.site_accuracy(np.zeros(3, int), np.zeros(4, int)), "truth")


def test_negative_integer_arguments_name_the_argument():
    raises(lambda: aag.render("O1", steps=-1), "steps", "-1")
    raises(lambda: aag.render("O1", steps=1, seed=-1), "seed")
    raises(lambda: aag.render("O1", steps=1, size=(-5, 10)), "size")
    raises(lambda: aag.extract_image(np.zeros((30, 30), np.uint8), roi=(-1, 0, 3, 3)), "roi", "-1")
    raises(lambda: aag.RawAspectData("a", labels(), ["h", "v", "c"], frequency=-1), "frequency")
    raises(lambda: aag.RawAspectData("a", labels(), ["h", "v", "c"], frequency=0), "frequency")
    raises(lambda: aag.sphere(frequency=-2), "frequency")
    raises(lambda: aag.sphere(frequency=2, seed=-3), "seed")
    raises(lambda: aag.sphere(frequency=2, omega_min=-1), "omega_min")
    raises(lambda: aag.mode_filter(np.array([0, 1]), window=-3), "window")
    raises(lambda: aag.boundary_f1(np.array([0, 1]), np.array([0, 1]), tolerance=-1), "tolerance")
