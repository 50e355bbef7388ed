#!/usr/bin/env python3
"""Copies a small fixture set out of a rendered Mitsuba set (render.sh):
the low-noise views of a few objects, stored as JPEG (quality 90, about a
tenth of the PNG's size) so the committed set stays a few MB, with their
truth.json and shades.json, under the layout tests/integration/mitsuba.rs
reads: DEST/<model base>/<object>/img_000.jpg ..., truth.json, shades.json,
and DEST/<model base>/manifest.json.

Usage: make-fixtures.py SRC DEST OBJECT...   (SRC as render.sh's OUT)
"""
import json
import os
import sys

from PIL import Image

QUALITY = 90


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    src, dest, objects = sys.argv[1], sys.argv[2], sys.argv[3:]
    bases = {}
    for o in objects:
        base = "polyhedra" if o.startswith("O") else "aircraft"
        bases.setdefault(base, []).append(o)
    for base, objs in bases.items():
        low = os.path.join(src, base, "low")
        manifest = json.load(open(os.path.join(low, "manifest.json")))
        entries = []
        for o in objs:
            out = os.path.join(dest, base, o)
            os.makedirs(out, exist_ok=True)
            truth = json.load(open(os.path.join(low, o, "truth.json")))
            names = []
            for n in truth["source"]["images"]:
                j = n.rsplit(".", 1)[0] + ".jpg"
                Image.open(os.path.join(low, o, n)).convert("RGB").save(
                    os.path.join(out, j), format="JPEG", quality=QUALITY)
                names.append(j)
            truth["source"]["images"] = names
            truth["source"]["fixture"] = f"low noise, stored as JPEG quality {QUALITY}"
            with open(os.path.join(out, "truth.json"), "w") as f:
                json.dump(truth, f)
            with open(os.path.join(src, base, "shades", o, "shades.json")) as f:
                shades = f.read()
            with open(os.path.join(out, "shades.json"), "w") as f:
                f.write(shades)
            entries.append({"object": o, "folder": o, "truth": f"{o}/truth.json", "images": names})
        manifest["objects"] = entries
        manifest["fixture"] = f"low noise, stored as JPEG quality {QUALITY}"
        with open(os.path.join(dest, base, "manifest.json"), "w") as f:
            json.dump(manifest, f, indent=1)


if __name__ == "__main__":
    main()
