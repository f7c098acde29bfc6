#!/usr/bin/python3
"""Presampled light tiles against their count and size (docs/performance.md "Light tiles: count and
size"): the sample's --light-tiles T --light-tile-size S on the contact scene with its default 1M VPLs,
the hybrid at 1 rpp.

Two readings per (T, S), each against the run without tiles:
- quality: the study's settings (128x72, 32 frames, 16 of warm-up, --trace-reference 512), SMAPE over
  the image and in the contact shadows, and flicker, averaged over --seeds. Every 8 x 8 block draws
  its candidates from one tile, so few or small tiles make neighbouring blocks share VPLs: the
  estimator stays unbiased (tests/sample_vulkan) but the pixels are more correlated.
- cost: --timing-size (default 320x180), 8 frames with 2 of warm-up, the median over frames of the
  initial and the presampling pass and of the frame; --repeats rounds, each round running every
  configuration once in a rotated order (interleaved: a slow minute of the shared machine falls on
  all configurations, not on one), the median over rounds reported.

Why: the tiles take the light-count step out of the initial pass (docs/results.md "Scaling") and put
T x S random draws per frame into their own pass; 128 x 1024, the method's authors' default, was
not tuned here before.

Usage: scripts/measure_light_tiles.py SAMPLE_EXE OUT_DIR [--tiles 32,128,512] [--sizes 256,1024,4096]
       [--seeds 1,2] [--repeats 3] [--timing-size 320x180]
(VK_DRIVER_FILES is set to lavapipe unless already set). Prints one row per configuration and
writes OUT_DIR/light_tiles.json.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

from measure_radius import size_arg  # the same WxH parsing
from traced_runs import run as traced_run

SCENE = "contact"


def timing_run(exe, out, args, size, tag):
    """One untraced run; returns (initial ms, presample ms, frame ms), medians over its frames."""
    d = os.path.join(out, "timing", tag)
    cmd = [exe, "--scene", SCENE, "--width", str(size[0]), "--height", str(size[1]), "--frames", "8", "--warmup", "2",
           "--method", "hybrid", "--out", d] + args
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stdout[-2000:]))
    with open(os.path.join(d, "record.json")) as f:
        r = json.load(f)
    pm = r["pass_ms_median"]
    return pm["initial"], pm.get("presample", 0.0), r["frame_ms_median"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("out")
    ap.add_argument("--tiles", default="32,128,512")
    ap.add_argument("--sizes", default="256,1024,4096")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--timing-size", default="320x180")
    a = ap.parse_args()
    try:
        tiles = [int(x) for x in a.tiles.split(",")]
        sizes = [int(x) for x in a.sizes.split(",")]
        seeds = [int(x) for x in a.seeds.split(",")]
        tw, th = size_arg(a.timing_size)
    except ValueError:
        ap.error("--tiles, --sizes, --seeds: comma-separated integers; --timing-size WxH")
    if a.repeats < 1:
        ap.error("--repeats must be at least 1")
    os.environ.setdefault("VK_DRIVER_FILES", "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
    configs = [(0, 0)] + [(t, s) for t in tiles for s in sizes if t * s <= 4194304]

    def args_of(c):
        return [] if c[0] == 0 else ["--light-tiles", str(c[0]), "--light-tile-size", str(c[1])]

    quality = {}
    for c in configs:
        s = [traced_run(a.exe, a.out, SCENE, ["--method", "hybrid"] + args_of(c), 32, seed, size=(128, 72), warmup=16,
                        trace=512)["trace"]["summary"] for seed in seeds]
        quality[c] = {k: sum(x[k] for x in s) / len(s) for k in ("smape", "smape_contact", "flicker")}
    times = {c: [] for c in configs}
    for rnd in range(a.repeats):
        order = configs[rnd % len(configs):] + configs[:rnd % len(configs)]
        for c in order:
            times[c].append(timing_run(a.exe, a.out, args_of(c), (tw, th), "t%d_s%d_round%d" % (c[0], c[1], rnd)))
    rows = []
    base_q, base_t = quality[(0, 0)], None
    print("%-6s %-6s %-8s | %-7s %-7s %-7s | %-8s %-9s %-8s %-8s" % ("tiles", "size", "draws", "smape", "contact", "flicker",
                                                                      "initial", "presample", "sum", "frame"))
    for c in configs:
        med = [statistics.median(x[i] for x in times[c]) for i in range(3)]
        if c == (0, 0):
            base_t = med
        row = dict(tiles=c[0], tile_size=c[1], draws=c[0] * c[1], seeds=seeds, repeats=a.repeats,
                   timing_size=[tw, th], quality=quality[c], initial_ms=med[0], presample_ms=med[1], frame_ms=med[2],
                   smape_ratio=quality[c]["smape"] / base_q["smape"],
                   initial_plus_presample_ratio=(med[0] + med[1]) / base_t[0], frame_ratio=med[2] / base_t[2])
        rows.append(row)
        print("%-6s %-6s %-8s | %.4f  %.4f  %.4f  | %-8.1f %-9.1f %-8.1f %-8.1f" % (
            c[0] or "off", c[1] or "-", c[0] * c[1] or "-", quality[c]["smape"], quality[c]["smape_contact"],
            quality[c]["flicker"], med[0], med[1], med[0] + med[1], med[2]), flush=True)
    with open(os.path.join(a.out, "light_tiles.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
