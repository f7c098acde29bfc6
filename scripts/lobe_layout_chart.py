#!/usr/bin/env python3
"""Bytes per pixel of the lobe state against the error they cost: docs/lobe_layout.png.

Reads the CSV of pdfsim_lobe_layout_study (tests/benchmarks/lobe_layout_study.cpp) and draws
  left:  the change of the acceptance weight S^beta against the float state over random pairs
         (max, 99.9 % quantile, mean; log scale) for the 4- and 8-byte layouts;
  right: the CPU scene's mean absolute error (whole image and contact shadows, 1 shadow ray per
         pixel) per layout and heuristic, with the seed-to-seed standard deviation as error bars.
The float state (no packing) is drawn at 20 bytes, its size in memory (the talk stored 16).

  scripts/lobe_layout_chart.py CSV [PNG]      (default PNG: docs/lobe_layout.png)
Needs python3-matplotlib (Debian) or matplotlib from PyPI. Exit 2 on bad arguments or input.
"""
import csv
import math
import os
import sys


def fail(msg):
    sys.stderr.write("lobe_layout_chart.py: %s\n" % msg)
    sys.exit(2)


def main(argv):
    if len(argv) < 2 or len(argv) > 3 or argv[1] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 0 if len(argv) == 2 and argv[1] in ("-h", "--help") else 2
    src = argv[1]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    dst = argv[2] if len(argv) == 3 else os.path.join(root, "docs", "lobe_layout.png")
    try:
        with open(src, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail("cannot read %s: %s" % (src, e))
    pairs, scene = {}, {}
    try:
        for r in rows:
            b = int(r["bytes"])
            if r["kind"] == "pairs":
                pairs[b] = {k: float(r[k]) for k in ("pair_max", "pair_p999", "pair_mean")}
            elif r["kind"] == "scene":
                scene.setdefault((r["heuristic"], b), []).append(
                    (float(r["mae_all_1rpp"]), float(r["mae_contact_1rpp"])))
    except (KeyError, ValueError) as e:
        fail("malformed CSV %s: %s" % (src, e))
    if not pairs or not scene:
        fail("%s holds no pair or scene rows" % src)

    try:
        import matplotlib
    except ImportError:
        fail("matplotlib is missing: apt-get install python3-matplotlib and run with /usr/bin/python3")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def x_of(b):
        return 20 if b == 0 else b

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.2))
    packed = sorted(b for b in pairs if b != 0)
    for key, label, style in (("pair_max", "max", "o-"), ("pair_p999", "99.9 % quantile", "s--"),
                              ("pair_mean", "mean", "^:")):
        ax0.plot([x_of(b) for b in packed], [pairs[b][key] for b in packed], style, label=label)
    ax0.axhline(0.02, color="grey", lw=0.8)
    ax0.text(4.2, 0.022, "0.02 (issue 5)", color="grey", fontsize=8)
    ax0.set_yscale("log")
    ax0.set_xticks([4, 8])
    ax0.set_xlabel("bytes per pixel")
    ax0.set_ylabel("|S^beta(packed) - S^beta(float)|")
    ax0.set_title("What the comparison sees (10^6 pairs, alpha 100, beta 30)", fontsize=9)
    ax0.legend(fontsize=8)

    heuristics = sorted({h for h, _ in scene})
    for h in heuristics:
        bs = sorted(b for hh, b in scene if hh == h)
        for idx, (what, style) in enumerate((("whole image", "-"), ("contact shadows", "--"))):
            means, sds = [], []
            for b in bs:
                v = [t[idx] for t in scene[(h, b)]]
                m = sum(v) / len(v)
                sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
                means.append(m)
                sds.append(sd)
            ax1.errorbar([x_of(b) for b in bs], means, yerr=sds, fmt="o" + style, capsize=3,
                         label="%s, %s" % (h, what))
    ax1.set_xticks([4, 8, 20])
    ax1.set_xticklabels(["4", "8", "20\n(float)"])
    ax1.set_xlabel("bytes per pixel")
    ax1.set_ylabel("mean absolute error, 1 rpp")
    ax1.set_title("What the image sees (CPU scene, seed-to-seed std as bars)", fontsize=9)
    ax1.legend(fontsize=7, ncol=2, loc="center right")
    fig.tight_layout()
    try:
        fig.savefig(dst, dpi=110)
    except OSError as e:
        fail("cannot write %s: %s" % (dst, e))
    print("wrote %s" % dst)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
