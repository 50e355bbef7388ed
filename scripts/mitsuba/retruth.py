#!/usr/bin/env python3
"""Recomputes the ground truth of rendered Mitsuba sets from their measured
face shades with the current aag (no Mitsuba needed): after a change of the
truth's rules or of `DetectorConfig`'s defaults.

Two layouts are understood:
  a render.sh set:  SET/<base>/shades/<object>/shades.json and
                    SET/<base>/<level>/<object>/truth.json
  the fixtures:     SET/<base>/<object>/shades.json and .../truth.json
Each truth.json keeps its `source` and gets the new `truth` and `sites`.

Usage: retruth.py [--aag BIN] SET...
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile


def truth_files(base_dir):
    """(object → [truth.json paths]), shades dir, camera of one model base."""
    out = {}
    shades = os.path.join(base_dir, "shades")
    if os.path.isdir(shades):
        levels = [d for d in sorted(os.listdir(base_dir))
                  if os.path.isfile(os.path.join(base_dir, d, "manifest.json"))]
        for lv in levels:
            for o in sorted(os.listdir(os.path.join(base_dir, lv))):
                t = os.path.join(base_dir, lv, o, "truth.json")
                if os.path.isfile(t):
                    out.setdefault(o, []).append(t)
        manifest = os.path.join(base_dir, levels[0], "manifest.json") if levels else None
    else:
        shades = base_dir
        for o in sorted(os.listdir(base_dir)):
            t = os.path.join(base_dir, o, "truth.json")
            if os.path.isfile(t) and os.path.isfile(os.path.join(base_dir, o, "shades.json")):
                out.setdefault(o, []).append(t)
        manifest = os.path.join(base_dir, "manifest.json")
    return out, shades, manifest


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sets", nargs="+")
    ap.add_argument("--aag", default="target/release/aag")
    a = ap.parse_args()
    for s in a.sets:
        for base in ("polyhedra", "aircraft"):
            d = os.path.join(s, base)
            if not os.path.isdir(d):
                continue
            files, shades, manifest = truth_files(d)
            if not files or not manifest:
                continue
            cam = json.load(open(manifest))["camera"]
            work = tempfile.mkdtemp(prefix="aag-retruth-")
            try:
                subprocess.run(
                    [a.aag, "-q", "synth", *files, "--camera", cam["projection"],
                     "--steps", str(cam["steps"]), "--size", f"{cam['width']}x{cam['height']}",
                     "--elevation", str(cam["elevation_deg"]), "--fov", str(cam["fov_deg"]),
                     "--distance", str(cam["distance"]), "--no-images", "--noise", "none",
                     "--face-shades", shades, "--out", os.path.join(work, "t")],
                    check=True, stdout=subprocess.DEVNULL)
                changed = 0
                for o, paths in files.items():
                    new = json.load(open(os.path.join(work, "t", o, "truth.json")))
                    for p in paths:
                        old = json.load(open(p))
                        changed += sum(x != y for x, y in zip(old["truth"], new["truth"]))
                        old["truth"], old["sites"] = new["truth"], new["sites"]
                        with open(p, "w") as f:
                            json.dump(old, f)
                print(f"{d}: {len(files)} objects, {changed} truth vectors changed",
                      file=sys.stderr)
            finally:
                shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
