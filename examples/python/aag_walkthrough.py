"""aag from Python, end to end: render a small synthetic model base, extract
its feature vectors from the NumPy views, build the AAGs, and plot the raw
versus the cleaned labels of each object (a class-distribution plot, as in
the paper's Figs. 10/11).

    python examples/python/aag_walkthrough.py [--out walkthrough.png] [--steps 100]

Needs `pip install ./python` (see docs/python.md) and matplotlib. Runs in CI
(.ci/run) with a reduced size; writes one PNG and prints Table I's rows.
"""

import argparse
import time

import matplotlib

matplotlib.use("Agg")  # no display: write a file
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import aag  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="walkthrough.png", help="PNG to write")
    ap.add_argument("--objects", default="O1,O2,O6", help="built-in objects of one model base")
    ap.add_argument("--steps", type=int, default=100, help="turntable steps (sites G)")
    ap.add_argument("--size", default="320x240", help="view size WIDTHxHEIGHT")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    w, h = (int(x) for x in args.size.split("x"))
    names = args.objects.split(",")

    # 1. Render: the views as (steps, H, W, 3) uint8 arrays, with exact truth.
    t0 = time.perf_counter()
    scene = aag.render(names, steps=args.steps, size=(w, h), seed=args.seed, noise="medium")
    print(f"rendered {len(names)} objects × {args.steps} views in {time.perf_counter() - t0:.1f} s")

    # 2. Extract ⟨h v r⟩ from each view (any uint8 array works: cv2.imread
    #    images with channel_order="bgr", skimage.io.imread ones as they are).
    features = "hvr" if scene.model_base == "polyhedra" else "hvc"
    objects = []
    for name in names:
        raw = aag.extract_images(
            scene.images[name], features, object=name, truth=scene.truth[name].truth
        )
        objects.append(raw)

    # 3. Build the model base's AAGs (Phases I–III with the shared
    #    ASSOC_TABLE), with the builder's defaults (Θmin = 4, Θp = 8,
    #    N_min = 8 sites; aag.builder_defaults()).
    result = aag.build(objects)
    m = result.metrics
    print(f"S(I) = {m['s_in']:.3f}  S(O) = {m['s_out']:.3f}  E(A) = {m['e']:.3f}  "
          f"aspects = {m['aspects']}  O.D.B. = {m['odb']:.1f} %  Correctness = {m['correctness']:.1f} %")
    if m.get("truth"):
        t = m["truth"]
        print(f"site accuracy vs truth: raw {t['accuracy_raw']:.1f} %, AAG {t['accuracy_out']:.1f} %")

    # 4. Plot raw vs cleaned labels (class index per site), truth overlaid.
    fig, axes = plt.subplots(len(names), 1, figsize=(9, 2.4 * len(names)), squeeze=False)
    for ax, a in zip(axes[:, 0], result):
        sites = np.arange(len(a))
        raw = a.raw.astype(float)
        raw[raw < 0] = np.nan
        ax.step(sites, raw, where="mid", color="0.6", label="raw aspect data")
        ax.step(sites, a.labels, where="mid", color="tab:blue", lw=2, label="AAG")
        if a.truth is not None:
            rows = {tuple(r): i for i, r in enumerate(result.classes.tolist())}
            truth = np.array([rows.get(tuple(r), np.nan) for r in a.truth.tolist()], dtype=float)
            ax.step(sites, truth, where="mid", color="tab:green", ls="--", label="truth")
        for start, extent, cls in a.aspects:
            ax.axvline(start, color="tab:blue", alpha=0.15)
        ax.set_title(f"{a.object}: {a.aspects.shape[0]} aspects, "
                     f"S(I) {a.metrics['s_in']:.2f} → S(O) {a.metrics['s_out']:.2f}")
        ax.set_ylabel("class index")
    axes[-1, 0].set_xlabel("turntable step (site)")
    axes[0, 0].legend(loc="upper right", fontsize="small")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
