#!/usr/bin/python3
"""The spatial radius against the image size (docs/results.md "The spatial radius"): a scene (the
built-in contact scene unless --scene names another) at the study's settings (1 rpp with
visibility reuse, 32 frames, 16 of warm-up, --trace-reference 512), geometric, pdfsim and the hybrid, at each image size and radius given, and
each method's SMAPE over the image, inside the contact-shadow pixels and over the pixels the
reference lights (smape_lit: without the pixels whose reference is 0) against geometric's at the
same size and radius.

Why: the default radius, 30 px, is the value for 1080p (PdfsimParams.spatial_radius). The study's
sweep runs at 128x72, where 30 px spans 15 times the share of the image it spans at 1920 pixels
wide, and the geometric test's light leak grows with the radius. Rows whose radius has the same
share of the width (30 x width / 1920, e.g. 2 px at 128 and 4 px at 256) compare the methods as the
talk's setting would.

Usage: scripts/measure_radius.py SAMPLE_EXE OUT_DIR [--sizes 128x72,256x144] [--radii 2,4,8,30]
       [--seeds 1,2] [--scene contact|NAME|PATH]
(VK_DRIVER_FILES is set to lavapipe unless already set). Prints one row per (size, radius) and
writes OUT_DIR/radius.json. About 3 s per run at 128x72 and 13 s at 256x144 on 2 cores.
"""
import argparse
import json
import os

from sweep_targets import _f, _ratio  # the sweep's own formatting and ratio (None-safe)
from traced_runs import run as traced_run

METHODS = ["geometric", "pdfsim", "hybrid"]


def _mean(xs):
    """Mean over seeds of a summary field; None when a seed lacks it (the trace's -1: an empty mask;
    missing: a record written before the field existed). A bias can be negative, so only -1 itself
    marks an empty mask."""
    return None if any(x is None or x == -1.0 for x in xs) else sum(xs) / len(xs)


def size_arg(text):
    w, h = text.lower().split("x")
    return int(w), int(h)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("out")
    ap.add_argument("--sizes", default="128x72,256x144")
    ap.add_argument("--radii", default="2,4,8,30")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--scene", default="contact", help="a built-in scene's name or a scene file (default contact)")
    a = ap.parse_args()
    try:
        sizes = [size_arg(s) for s in a.sizes.split(",")]
        radii = [float(r) for r in a.radii.split(",")]
        seeds = [int(s) for s in a.seeds.split(",")]
    except ValueError:
        ap.error("--sizes WxH,..., --radii and --seeds: comma-separated numbers")
    os.environ.setdefault("VK_DRIVER_FILES", "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
    rows = []
    print("%-8s %-6s %-7s | %-9s %-9s | %-8s %-8s | %-8s %-8s | %-8s %-8s" % (
        "size", "radius", "1920-eq", "geo", "geo shad", "pdfsim/g", "hybrid/g", "pdf shad", "hyb shad", "pdf lit", "hyb lit"))
    for w, h in sizes:
        for radius in radii:
            m = {}
            for method in METHODS:
                # One folder per size: a run's folder is named by its scene, seed and options only.
                out = os.path.join(a.out, "%dx%d" % (w, h))
                s = [traced_run(a.exe, out, a.scene, ["--method", method, "--radius", "%g" % radius], 32, seed,
                                size=(w, h), warmup=16, trace=512)["trace"]["summary"] for seed in seeds]
                m[method] = {k: _mean([x.get(k) for x in s]) for k in ("smape", "smape_contact", "bias_contact",
                                                                            "smape_lit")}
            g = m["geometric"]
            row = dict(scene=a.scene, width=w, height=h, radius=radius, radius_at_1920=radius * 1920.0 / w, seeds=seeds, methods=m)
            for method in ("pdfsim", "hybrid"):
                for key, field in (("", "smape"), ("_contact", "smape_contact"), ("_lit", "smape_lit")):
                    row["%s%s_ratio" % (method, key)] = _ratio(m[method][field], g[field])
            rows.append(row)
            print("%-8s %-6g %-7.0f | %-9s %-9s | %-8s %-8s | %-8s %-8s | %-8s %-8s" % (
                "%dx%d" % (w, h), radius, row["radius_at_1920"], _f(g["smape"], "%.4f"), _f(g["smape_contact"], "%.4f"),
                _f(row["pdfsim_ratio"]), _f(row["hybrid_ratio"]), _f(row["pdfsim_contact_ratio"]),
                _f(row["hybrid_contact_ratio"]), _f(row["pdfsim_lit_ratio"]), _f(row["hybrid_lit_ratio"])), flush=True)
    with open(os.path.join(a.out, "radius.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
