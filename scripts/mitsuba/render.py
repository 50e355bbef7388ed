#!/usr/bin/env python3
"""Turntable views of aag's built-in models rendered by Mitsuba 3: a second,
independent renderer as a development source for the feature detectors
(issue #14).

The models come from `aag synth --export-meshes` (one PLY per surface patch,
with its colour); Mitsuba path-traces them with a perspective camera (the
same pinhole as `aag synth --camera perspective`), two soft area lights, a
dim sky, a textured floor and coloured rough-plastic paint. Each view is
rendered once without sensor noise; the sensor model (seeded by seed,
object, step and level) then makes the low / medium / high images.

The ground truth is aag's (`aag synth --face-shades`): our geometry with the
same camera, and the contrast rule read from this renderer: for every view
a shape-index pass says which patch each pixel sees, and the grey level of a
patch is the median over its interior (2 px in from its outline) in the
noise-free render, and so is each of its display-encoded channels (its
colour); the floor's are the medians of a ring 3-10 px around the
silhouette. An edge counts, and two adjacent faces (or a face and the
floor) are two regions, when their colours differ by at least
`min_contrast_grey` in grey or in hue (aag's `synth::colour_distance`:
equal-grey faces of different hue are apart), as for our renderer.

Output (the layout of `aag synth`):
  OUT/<level>/<object>/img_000.png ...   (JPEG with --jpeg-fixture)
  OUT/<level>/<object>/truth.json
  OUT/<level>/manifest.json
  OUT/shades/<object>/shades.json        (the measured face shades)

Usage: see render.sh (which pins and installs Mitsuba).
"""

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from PIL import Image

import drjit as dr
import mitsuba as mi

mi.set_variant("scalar_rgb")

# Sensor model per level: Gaussian noise (grey levels), blur (px), JPEG
# quality (None = lossless). The same figures as aag's own levels
# (src/synth/noise.rs).
LEVELS = {
    "none": (0.0, 0.0, None),
    "low": (2.0, 0.5, None),
    "medium": (5.0, 0.8, 85),
    "high": (10.0, 1.2, 60),
}
# Lights, in the camera-fixed turntable frame (azimuth from the camera
# direction, positive = camera's left; elevation), as aag's studio: a large
# soft box as key, a smaller fill, a dim sky.
KEY = dict(azimuth=60.0, elevation=50.0, distance=6.0, half_size=1.6, irradiance=3.0)
FILL = dict(azimuth=-60.0, elevation=20.0, distance=6.0, half_size=1.2, irradiance=0.5)
SKY_RADIANCE = 0.12
FLOOR_HALF_SIZE = 25.0  # bounding radii
INTERIOR_ERODE_PX = 2
SILHOUETTE_CHECK_PX = 4.0
RING_PX = (3, 10)
LUMA = np.array([0.2126, 0.7152, 0.0722])


def direction(az_deg, el_deg):
    a, e = np.radians(az_deg), np.radians(el_deg)
    return np.array([-np.sin(a) * np.cos(e), -np.cos(a) * np.cos(e), np.sin(e)])


def floor_texture(seed):
    """A felt-like turntable mat: fine grain and soft blotches, linear RGB."""
    rng = np.random.default_rng(seed)
    n = 512
    fine = rng.normal(0.0, 1.0, (n, n))
    coarse = rng.normal(0.0, 1.0, (n // 16, n // 16))
    coarse = np.kron(coarse, np.ones((16, 16)))
    coarse = blur(coarse, 6.0)
    coarse /= coarse.std() + 1e-9
    v = 0.42 + 0.025 * fine + 0.03 * coarse
    tint = np.array([1.0, 0.97, 0.9])
    return np.clip(v[..., None] * tint, 0.05, 0.95).astype(np.float32)


def blur(a, sigma):
    """Separable Gaussian blur of a 2-D (or H×W×C) array, clamped border."""
    if sigma <= 0:
        return a
    r = max(1, int(np.ceil(3 * sigma)))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    for axis in (0, 1):
        pad = [(0, 0)] * a.ndim
        pad[axis] = (r, r)
        p = np.pad(a, pad, mode="edge")
        out = np.zeros_like(a, dtype=np.float64)
        for i, w in enumerate(k):
            sl = [slice(None)] * a.ndim
            sl[axis] = slice(i, i + a.shape[axis])
            out += w * p[tuple(sl)]
        a = out
    return a


def view_rng(seed, obj, step, level):
    h = hashlib.sha256(f"{seed}/{obj}/{step}/{level}".encode()).digest()
    return np.random.default_rng(int.from_bytes(h[:8], "little"))


def sensor(clean, sigma, blur_px, jpeg, rng):
    """Clean sRGB uint8 image → what the camera records."""
    a = clean.astype(np.float64)
    a = blur(a, blur_px)
    a = a + rng.normal(0.0, sigma, a.shape) if sigma > 0 else a
    img = Image.fromarray(np.clip(np.rint(a), 0, 255).astype(np.uint8))
    if jpeg:
        import io

        buf = io.BytesIO()
        img.save(buf, format="JPEG", quality=jpeg)
        img = Image.open(io.BytesIO(buf.getvalue())).convert("RGB")
    return img


class Camera:
    """aag's perspective turntable camera (src/synth/camera.rs)."""

    def __init__(self, cam, radius):
        self.w, self.h = cam["width"], cam["height"]
        self.e = np.radians(cam["elevation_deg"])
        self.fov = cam["fov_deg"]
        self.f = self.h / 2.0 / np.tan(np.radians(self.fov) / 2.0)
        self.dist = cam["distance"] * radius
        self.toward = np.array([0.0, -np.cos(self.e), np.sin(self.e)])

    def project(self, q):
        up = q[:, 1] * np.sin(self.e) + q[:, 2] * np.cos(self.e)
        depth = q[:, 1] * np.cos(self.e) - q[:, 2] * np.sin(self.e)
        z = self.dist + depth
        return np.stack([self.w / 2 + self.f * q[:, 0] / z, self.h / 2 - self.f * up / z], 1)


def turn(points, theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.stack(
        [c * points[:, 0] - s * points[:, 1], s * points[:, 0] + c * points[:, 1], points[:, 2]], 1
    )


def read_ply_vertices(path):
    with open(path) as f:
        lines = f.read().split("\n")
    n = int(next(l for l in lines if l.startswith("element vertex")).split()[-1])
    start = lines.index("end_header") + 1
    return np.array([[float(x) for x in l.split()[:3]] for l in lines[start : start + n]])


def scene_dict(scene, mesh_dir, camera, theta, spp, aov, floor_tex):
    r = scene["radius"]
    centre = np.array(scene["centre"])
    T = mi.ScalarTransform4f
    obj_to_world = T().rotate([0, 0, 1], float(np.degrees(theta))) @ T().translate(
        [float(-c) for c in centre]
    )
    origin = camera.toward * camera.dist
    d = {
        "type": "scene",
        "sensor": {
            "type": "perspective",
            "fov": camera.fov,
            "fov_axis": "y",
            "to_world": T().look_at(origin=origin.tolist(), target=[0, 0, 0], up=[0, 0, 1]),
            "film": {
                "type": "hdrfilm",
                "width": camera.w,
                "height": camera.h,
                "rfilter": {"type": "box"} if aov else {"type": "gaussian"},
                "pixel_format": "rgb",
            },
            "sampler": {"type": "independent", "sample_count": 1 if aov else spp},
        },
        "integrator": {"type": "aov", "aovs": "si:shape_index"}
        if aov
        else {"type": "path", "max_depth": 6},
    }
    for i, p in enumerate(scene["patches"]):
        d[f"patch_{i:03d}"] = {
            "type": "ply",
            "filename": os.path.join(mesh_dir, p["file"]),
            "to_world": obj_to_world,
            "face_normals": p["kind"] == "planar",
            # The shape-index pass gives each patch its own BSDF: Mitsuba
            # merges meshes that share a material into one shape.
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [(i + 1) / 1024, 0.5, 0.5]}}
            if aov
            else {
                "type": "roughplastic",
                "distribution": "ggx",
                "alpha": 0.35,
                "diffuse_reflectance": {"type": "rgb", "value": [float(a) for a in p["albedo"]]},
                "specular_reflectance": {"type": "rgb", "value": 0.5},
            },
        }
    zg = scene["min_z"] - centre[2]
    d["floor"] = {
        "type": "rectangle",
        "to_world": T().translate([0, 0, float(zg)]) @ T().scale(FLOOR_HALF_SIZE * r),
        "bsdf": {
            "type": "diffuse",
            "reflectance": {
                "type": "bitmap",
                "bitmap": mi.Bitmap(floor_tex),
                "raw": True,
                "to_uv": mi.ScalarTransform4f().scale([12.0, 12.0, 1.0]),
            },
        },
    }
    if not aov:
        for name, L in (("key", KEY), ("fill", FILL)):
            pos = direction(L["azimuth"], L["elevation"]) * L["distance"] * r
            hs = L["half_size"] * r
            # Irradiance at the centre ≈ radiance · area / distance².
            radiance = L["irradiance"] * (L["distance"] * r) ** 2 / (2 * hs) ** 2
            d[name] = {
                "type": "rectangle",
                "to_world": T().look_at(origin=pos.tolist(), target=[0, 0, 0], up=[0, 0, 1])
                @ T().scale(hs),
                "emitter": {"type": "area", "radiance": {"type": "rgb", "value": radiance}},
            }
        d["sky"] = {"type": "constant", "radiance": {"type": "rgb", "value": SKY_RADIANCE}}
    return d


def shift_and(mask, k):
    """Erosion by a (2k+1)² square."""
    out = mask.copy()
    h, w = mask.shape
    p = np.pad(mask, k, constant_values=False)
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            out &= p[k + dy : k + dy + h, k + dx : k + dx + w]
    return out


def dilate(mask, k):
    return ~shift_and(~mask, k)


def measure(clean, ids, patch_of_index, floor_index):
    """Face shades of one view: the median grey and the median of each
    display-encoded channel (sRGB 0-255) of each patch's interior, and of the
    floor ring around the silhouette."""
    rgb = clean.astype(np.float64)
    grey = rgb @ LUMA
    patches, colours = {}, {}
    obj = np.zeros(ids.shape, bool)
    for idx, patch in patch_of_index.items():
        m = ids == idx
        if not m.any():
            continue
        obj |= m
        inner = shift_and(m, INTERIOR_ERODE_PX)
        use = inner if inner.sum() >= 5 else m
        patches[str(patch)] = round(float(np.median(grey[use])), 2)
        colours[str(patch)] = [round(float(c), 2) for c in np.median(rgb[use], axis=0)]
    ring = dilate(obj, RING_PX[1]) & ~dilate(obj, RING_PX[0]) & (ids == floor_index)
    if not ring.any():
        ring = ids == floor_index
    if not ring.any():
        ring = np.ones(ids.shape, bool)
    background = round(float(np.median(grey[ring])), 2)
    background_colour = [round(float(c), 2) for c in np.median(rgb[ring], axis=0)]
    return patches, background, obj, colours, background_colour


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("targets", nargs="+", help="aircraft, polyhedra or object names")
    ap.add_argument("--aag", default="target/release/aag")
    ap.add_argument("--out", required=True)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--levels", default="low,medium,high")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--size", default="320x240")
    ap.add_argument("--elevation", type=float, default=30.0)
    ap.add_argument("--fov", type=float, default=25.0)
    ap.add_argument("--distance", type=float, default=5.0)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--resume", action="store_true",
                    help="keep objects whose images and shades.json are already in OUT")
    ap.add_argument("--jpeg-fixture", type=int, default=0, metavar="Q",
                    help="write img_NNN.jpg at quality Q after the sensor model (small fixtures)")
    a = ap.parse_args()
    levels = a.levels.split(",")
    for lv in levels:
        if lv not in LEVELS:
            sys.exit(f"error: --levels: `{lv}` is not one of {', '.join(LEVELS)}")
    dr.set_thread_count(a.threads)
    cam_flags = ["--camera", "perspective", "--steps", str(a.steps), "--size", a.size,
                 "--elevation", str(a.elevation), "--fov", str(a.fov), "--distance", str(a.distance)]
    work = tempfile.mkdtemp(prefix="aag-mitsuba-")
    try:
        meshes = os.path.join(work, "meshes")
        subprocess.run([a.aag, "-q", "synth", *a.targets, *cam_flags, "--no-images",
                        "--export-meshes", "--noise", "none", "--out", meshes], check=True)
        manifest = json.load(open(os.path.join(meshes, "manifest.json")))
        camera_cfg = manifest["camera"]
        floor_tex = floor_texture(a.seed)
        out_shades = os.path.join(a.out, "shades")
        ext = "jpg" if a.jpeg_fixture else "png"
        digits = max(3, len(str(a.steps - 1)))
        names = [f"img_{s:0{digits}d}.{ext}" for s in range(a.steps)]
        t0 = time.time()
        for o in manifest["objects"]:
            name = o["object"]
            mesh_dir = os.path.join(meshes, name, "mesh")
            scene = json.load(open(os.path.join(mesh_dir, "scene.json")))
            camera = Camera(camera_cfg, scene["radius"])
            verts = np.concatenate(
                [read_ply_vertices(os.path.join(mesh_dir, p["file"])) for p in scene["patches"]]
            ) - np.array(scene["centre"])
            views = []
            for lv in levels:
                os.makedirs(os.path.join(a.out, lv, name), exist_ok=True)
            shades_file = os.path.join(out_shades, name, "shades.json")
            if a.resume and os.path.exists(shades_file) and all(
                os.path.exists(os.path.join(a.out, lv, name, n)) for lv in levels for n in names
            ):
                print(f"{name}: already rendered", file=sys.stderr)
                continue
            for step in range(a.steps):
                theta = 2 * np.pi * step / a.steps
                sc = mi.load_dict(scene_dict(scene, mesh_dir, camera, theta, a.spp, False, floor_tex))
                seed = int.from_bytes(
                    hashlib.sha256(f"{a.seed}/{name}/{step}".encode()).digest()[:4], "little")
                rgb = mi.render(sc, seed=seed)
                clean = np.array(mi.util.convert_to_bitmap(rgb))[..., :3]
                sa = mi.load_dict(scene_dict(scene, mesh_dir, camera, theta, a.spp, True, floor_tex))
                ids = np.rint(np.array(mi.render(sa, seed=seed))[..., 0]).astype(int)
                order = [s.id() for s in sa.shapes()]
                patch_of_index = {i + 1: int(k.split("_")[1]) for i, k in enumerate(order)
                                  if k.startswith("patch_")}
                floor_index = order.index("floor") + 1
                patches, background, obj, colours, background_colour = measure(
                    clean, ids, patch_of_index, floor_index)
                # Self-check: Mitsuba's silhouette lies where our camera
                # projects the mesh (bounding boxes within SILHOUETTE_CHECK_PX;
                # a thin tip can fall between the shape-index pass's samples).
                xy = camera.project(turn(verts, theta))
                ys, xs = np.nonzero(obj)
                if len(xs):
                    got = np.array([xs.min(), ys.min(), xs.max() + 1, ys.max() + 1])
                    want = np.array([xy[:, 0].min(), xy[:, 1].min(), xy[:, 0].max(), xy[:, 1].max()])
                    off = np.abs(got - np.clip(want, 0, [camera.w, camera.h] * 2)).max()
                    if off > SILHOUETTE_CHECK_PX:
                        sys.exit(f"error: {name} step {step}: Mitsuba's silhouette is {off:.1f} px "
                                 "from aag's projection (camera mismatch)")
                views.append({"step": step, "background": background, "patches": patches,
                              "background_colour": background_colour, "colours": colours})
                for lv in levels:
                    sigma, bl, jpeg = LEVELS[lv]
                    img = sensor(clean, sigma, bl, jpeg, view_rng(a.seed, name, step, lv))
                    path = os.path.join(a.out, lv, name, names[step])
                    if a.jpeg_fixture:
                        img.save(path, format="JPEG", quality=a.jpeg_fixture)
                    else:
                        img.save(path, format="PNG", optimize=True)
            os.makedirs(os.path.join(out_shades, name), exist_ok=True)
            with open(os.path.join(out_shades, name, "shades.json"), "w") as f:
                json.dump({"object": name, "views": views}, f, separators=(",", ":"))
            print(f"{name}: {a.steps} views, {time.time() - t0:.0f} s", file=sys.stderr)
        truth_dir = os.path.join(work, "truth")
        subprocess.run([a.aag, "-q", "synth", *a.targets, *cam_flags, "--no-images",
                        "--noise", "none", "--face-shades", out_shades, "--out", truth_dir],
                       check=True)
        source_extra = {
            "generator": "scripts/mitsuba/render.py",
            "renderer": f"mitsuba {mi.__version__} scalar_rgb, path tracer, {a.spp} spp",
            "seed": a.seed,
        }
        for lv in levels:
            objects = []
            for o in manifest["objects"]:
                name = o["object"]
                truth = json.load(open(os.path.join(truth_dir, name, "truth.json")))
                truth["source"].update(source_extra)
                truth["source"]["images"] = names
                truth["source"]["noise"] = lv
                with open(os.path.join(a.out, lv, name, "truth.json"), "w") as f:
                    json.dump(truth, f)
                objects.append({"object": name, "folder": name, "truth": f"{name}/truth.json",
                                "images": names})
            m = {k: manifest[k] for k in ("model_base", "features", "camera", "detector")}
            m.update(source_extra)
            m["noise"] = lv
            m["objects"] = objects
            with open(os.path.join(a.out, lv, "manifest.json"), "w") as f:
                json.dump(m, f, indent=1)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
