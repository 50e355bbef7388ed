"""The binding's overhead: building a model base's AAGs from NumPy arrays in
Python against the same build through the CLI's JSON (`aag build`), side by
side in one run, interleaved, median of N repeats.

    python python/bench/bench_build.py [--repeats 7] [--aag target/release/aag]

Three ways, same model base, same parameters, same result (checked):
  numpy  aag.build_arrays(arrays)               arrays → AAGs (+ documents in memory)
         (and, alone, the arrays → RawAspectData conversion it starts with)
  json   aag.build(aag.read_model_base(files))  labels files → AAGs, in Python
  cli    `aag --quiet build FILES --out D --no-report`  a process: read, build, write
Model bases: random piecewise-constant ⟨h v c⟩ sequences with flicker, seeded.
Prints a Markdown table; timings are wall-clock on whatever machine runs it.
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import aag

ROOT = pathlib.Path(__file__).resolve().parents[2]


def model_base(objects: int, sites: int, seed: int):
    rng = np.random.default_rng(seed)
    labels, truth = {}, {}
    for i in range(objects):
        n_aspects = rng.integers(4, 12)
        cuts = np.sort(rng.choice(np.arange(1, sites), n_aspects - 1, replace=False))
        classes = rng.integers(0, 5, size=(n_aspects, 3))
        t = np.repeat(classes, np.diff(np.concatenate([[0], cuts, [sites]])), axis=0)
        noisy = t.copy()
        flip = rng.random(sites) < 0.1
        noisy[flip] += rng.integers(-1, 2, size=(flip.sum(), 3))
        noisy = np.clip(noisy, 0, None)
        labels[f"obj_{i}"], truth[f"obj_{i}"] = noisy, t
    return labels, truth


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--aag", default=str(ROOT / "target" / "release" / "aag"), help="the CLI binary")
    ap.add_argument("--sizes", default="2x200,20x200,20x2000,50x10000", help="OBJECTSxSITES,...")
    args = ap.parse_args()
    print(f"CLI: {args.aag}; {os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f}")
    print()
    print("| model base | numpy → AAG (Python) | of which arrays → RawAspectData | JSON files → AAG (Python) | `aag build` (process) | numpy / cli |")
    print("|---|---|---|---|---|---|")
    for spec in args.sizes.split(","):
        m, g = (int(x) for x in spec.split("x"))
        labels, truth = model_base(m, g, seed=m * 100003 + g)
        with tempfile.TemporaryDirectory() as tmp:
            tmp = pathlib.Path(tmp)
            objects = [aag.RawAspectData(n, x, ["h", "v", "c"], truth=truth[n]) for n, x in labels.items()]
            files = []
            for o in objects:
                p = tmp / f"{o.object}.json"
                o.save(p)
                files.append(p)
            times = {"numpy": [], "arrays": [], "json": [], "cli": []}
            out_dir = tmp / "out"
            ref = None
            for r in range(args.repeats):
                t, res = timed(lambda: aag.build_arrays(labels, ["h", "v", "c"], truth=truth))
                times["numpy"].append(t)
                t, objs = timed(lambda: [aag.RawAspectData(n, x, ["h", "v", "c"], truth=truth[n]) for n, x in labels.items()])
                times["arrays"].append(t)
                t, res2 = timed(lambda: aag.build(aag.read_model_base(files)))
                times["json"].append(t)
                t, _ = timed(
                    lambda: subprocess.run(
                        [args.aag, "--quiet", "build", *map(str, files), "--out", str(out_dir), "--no-report"],
                        check=True,
                    )
                )
                times["cli"].append(t)
                if ref is None:
                    ref = res.files()
                    assert res2.files() == ref
                    for name, text in ref.items():
                        assert (out_dir / name).read_text() == text, name
            med = {k: statistics.median(v) for k, v in times.items()}
            print(
                f"| {m} objects × {g} sites | {med['numpy'] * 1e3:.1f} ms | {med['arrays'] * 1e3:.2f} ms | {med['json'] * 1e3:.1f} ms "
                f"| {med['cli'] * 1e3:.1f} ms | {med['numpy'] / med['cli']:.2f} |"
            )


if __name__ == "__main__":
    main()
