"""Baselines and measures over 1-D label arrays."""

import numpy as np

import aag


def test_mode_filter_removes_a_blip_and_keeps_labels():
    raw = np.array([7, 7, 7, 7, 100, 7, 7, 7, 3, 3, 3, 3, 3, 3, 3, 7])
    out = aag.mode_filter(raw, window=5)
    assert out.tolist() == [7, 7, 7, 7, 7, 7, 7, 7, 3, 3, 3, 3, 3, 3, 3, 7]


def test_mode_filter_fills_missing_views():
    raw = np.array([2, 2, -1, -1, -1, -1, -1, 3])
    assert (aag.mode_filter(raw, window=3) >= 0).all()


def test_potts_trades_flips_against_boundaries():
    raw = np.array([0, 0, 0, 0, 0, 5, 5, 0, 0, 0, 0, 0])
    assert aag.potts_circle(raw, lam=1.5).tolist() == [0] * 12
    assert aag.potts_circle(raw, lam=0.5).tolist() == raw.tolist()


def test_measures():
    t = np.array([0, 0, 0, 1, 1, 1, 2, 2])
    p = np.array([0, 0, 1, 1, 1, 1, 2, 2])
    assert aag.site_accuracy(p, t) == 87.5
    assert aag.boundary_f1(p, t, tolerance=1) == 1.0
    assert aag.boundary_f1(p, t, tolerance=0) < 1.0


def test_baselines_on_an_aag_raw_labels(root):
    objects = aag.read_model_base([root / "fixtures/labels/sim_0.json"])
    a = aag.build(objects)[0]
    truth = objects[0].truth
    classes = a.classes
    idx = np.array([int(np.flatnonzero((classes == r).all(axis=1))[0]) if (classes == r).all(axis=1).any() else -2 for r in truth])
    raw_acc = aag.site_accuracy(a.raw, idx)
    assert aag.site_accuracy(aag.mode_filter(a.raw), idx) >= raw_acc - 5
    assert abs(aag.site_accuracy(a.labels, idx) - a.metrics["truth"]["accuracy_out"]) < 1e-9
