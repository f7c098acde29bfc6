#!/usr/bin/python3
"""The grid behind the defaults history_cap = 4 and hybrid_count_scale (N0) = 4 (docs/results.md,
"Shorter histories"): for each temporal history cap and N0, on the scenes of tests/stability_sample
(96x64, seeds 1 and 2, --trace-reference 256) with the numbers those tests compute:

  - cold start (disocclusion.json, frames 0..31): the first frame whose SMAPE (mean over the seeds)
    is within 10 % of the steady one (frames 24..31), and that steady SMAPE;
  - moving occluder (occluder_slide.json, 28 frames): SMAPE over the pixels whose reference changed,
    pixel-weighted over frames 16..27, and its difference to geometric at the same history cap;
  - the built-in contact scene at the study's settings (128x72, 32 frames, 16 of warm-up,
    --trace-reference 512, seed 1): SMAPE, contact-shadow SMAPE and flicker.

Usage: scripts/measure_history_grid.py SAMPLE_EXE OUT_DIR [--caps 3,4,5,10,20] [--n0 1,2,4,8,20]
(VK_DRIVER_FILES is set to lavapipe unless already set). Prints one row per (cap, method, N0) and
writes OUT_DIR/grid.json. About 10 s per row on 2 cores.
"""
import argparse
import json
import os

from traced_runs import STABILITY_SCENES, masked_mean, run as traced_run


def run(exe, out, scene, args, frames, seed, size, warmup, trace):
    return traced_run(exe, out, scene, args, frames, seed, size=size, warmup=warmup, trace=trace)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("out")
    ap.add_argument("--caps", default="3,4,5,10,20")
    ap.add_argument("--n0", default="1,2,4,8,20")
    a = ap.parse_args()
    os.environ.setdefault("VK_DRIVER_FILES", "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
    small, seeds = (96, 64), (1, 2)
    rows = []
    print("%-4s %-9s %-4s | %-5s %-7s | %-7s %-8s | %-7s %-7s %-7s" %
          ("cap", "method", "N0", "cold", "steady", "occ", "occ-geo", "contact", "shadow", "flicker"))
    for cap in [c for c in a.caps.split(",")]:
        geo_occ = None
        for method, n0 in [("geometric", None)] + [("hybrid", n) for n in a.n0.split(",")]:
            args = ["--method", method, "--history-cap", cap] + (["--n0", n0] if n0 else [])
            curves, occ = [], []
            for s in seeds:
                r = run(a.exe, a.out, os.path.join(STABILITY_SCENES, "disocclusion.json"), args, 32, s, small, 0, 256)
                curves.append([f["smape"] for f in r["trace"]["frames"]])
                r = run(a.exe, a.out, os.path.join(STABILITY_SCENES, "occluder_slide.json"), args, 28, s, small, 0, 256)
                occ.append(masked_mean(r, "smape_changed", "changed_pixels", 16, 27))
            curve = [sum(c[f] for c in curves) / len(curves) for f in range(32)]
            steady = sum(curve[24:32]) / 8
            cold = next((f for f in range(32) if curve[f] <= 1.1 * steady), 32)
            o = sum(occ) / len(occ)
            if method == "geometric":
                geo_occ = o
            c = run(a.exe, a.out, "contact", args, 32, 1, (128, 72), 16, 512)["trace"]["summary"]
            row = dict(cap=float(cap), method=method, n0=float(n0) if n0 else None, cold_frame=cold, steady=steady,
                       occluder=o, occluder_minus_geometric=o - geo_occ, contact_smape=c["smape"],
                       contact_shadow_smape=c["smape_contact"], contact_flicker=c["flicker"])
            rows.append(row)
            print("%-4s %-9s %-4s | %-5d %.4f  | %.4f  %+.4f  | %.4f  %.4f  %.4f" %
                  (cap, method, n0 or "-", cold, steady, o, o - geo_occ, c["smape"], c["smape_contact"], c["flicker"]), flush=True)
    with open(os.path.join(a.out, "grid.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
