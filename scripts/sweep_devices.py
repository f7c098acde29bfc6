#!/usr/bin/python3
"""sweep_devices.py - the same sweep on two or more Vulkan devices, side by side (issue 7: "run the
quick sweep there as well and chart both devices").

Each OUT is the output folder of one `scripts/sweep.py --mode MODE --out OUT` run on one device
(e.g. lavapipe here and a GPU on a lent machine). Writes into --charts (default: the first OUT's
charts/ folder):
  devices_<mode>_ms_vs_smape.png|svg  per scene: ms per frame (log scale) against SMAPE, one curve per
                                      method over rpp and one line style per device
  devices_<mode>.md                   per device: the frame-time ratios pdfsim/geometric and
                                      hybrid/geometric at equal rpp (from the interleaved timing runs,
                                      timing_<mode>.csv, their paired spatial-pass timing, and from
                                      the sweep rows), how far the devices' SMAPE of the
                                      same configuration lie apart, and the spatial pass over
                                      k = 0..8 neighbours where a folder has neighbors_<mode>.csv
A device is named by its records (OUT/runs/*.json: device, driver, shadow rays), or by --labels.

  scripts/sweep_devices.py --mode quick results/quick_lavapipe results/quick_h100 --charts docs/results

Exit status: 0; 2 for a bad command line, a missing or empty CSV, or fewer than two folders.
"""
import argparse
import glob
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_aggregate  # noqa: E402
import sweep_plan  # noqa: E402
import sweep_targets  # noqa: E402

STYLES = ["-", "--", ":", "-."]
MARKERS = ["o", "s", "^", "D"]


def fail(msg):
    sys.stderr.write("sweep_devices.py: %s\n" % msg)
    sys.exit(2)


def device_label(out):
    """'device, driver, shadow rays' of the folder's first record (they are one device's)."""
    labels = set()
    for path in sorted(glob.glob(os.path.join(out, "runs", "*.json")))[:50]:
        try:
            with open(path) as f:
                r = json.load(f)
        except (OSError, ValueError):
            continue
        labels.add("%s, %s, shadow rays: %s" % (r.get("device", "?"), r.get("driver", "?"), r.get("shadow_rays", "bvh")))
    if not labels:
        return os.path.basename(os.path.normpath(out))
    return " | ".join(sorted(labels))


def load(out, mode):
    path = os.path.join(out, "sweep_%s.csv" % mode)
    if not os.path.isfile(path):
        fail("%s: no sweep_%s.csv (run scripts/sweep.py --mode %s --out %s first)" % (out, mode, mode, out))
    rows = sweep_aggregate.read_csv(path)
    if not rows:
        fail("%s is empty" % path)
    timing_path = os.path.join(out, "timing_%s.csv" % mode)
    timing = sweep_aggregate.read_csv(timing_path) if os.path.isfile(timing_path) else []
    return rows, timing


def load_neighbors(out, mode):
    """The neighbours series (neighbors_<mode>.csv), empty where the sweep ran without scaling."""
    path = os.path.join(out, "neighbors_%s.csv" % mode)
    return sweep_aggregate.read_csv(path) if os.path.isfile(path) else []


def defaults(rows, **kw):
    return [r for r in rows if r["variant"] == "default" and r["normalization"] == "inv_m" and r["bias_correction"] == "off"
            and all(r.get(k) == v for k, v in kw.items())]


def config_key(r):
    return tuple(r.get(k) for k in ("scene", "method", "visibility", "rpp", "variant", "normalization", "bias_correction",
                                    "width", "height"))


def ratios(rows, timing):
    """{(source, scene, rpp): {method: ratio to geometric}} from the timing runs (medians of the
    interleaved repeats, and their paired spatial-pass timing) and from the sweep rows (ms_frame of
    the default configurations)."""
    out = {}
    by = {}
    for r in timing:
        by.setdefault((r["scene"], r["rpp"]), {}).setdefault(r["method"], []).append(r["ms_frame"])
    for (scene, rpp), ms in by.items():
        if "geometric" in ms:
            g = statistics.median(ms["geometric"])
            out[("timing runs", scene, rpp)] = {m: statistics.median(v) / g for m, v in ms.items() if m != "geometric" and g > 0}
    # The timing runs' paired spatial-pass timing (sweep_aggregate.PAIRED_COLUMNS): the frame ratio
    # with geometric's spatial pass on the same inputs, where the records have it.
    for r in timing:
        v = r.get("frame_ratio_paired")
        if r["method"] != "geometric" and isinstance(v, float) and math.isfinite(v):
            out.setdefault(("paired spatial pass", r["scene"], r["rpp"]), {})[r["method"]] = v
    for r in defaults(rows, visibility="reuse", method="geometric"):
        g = r["ms_frame"]
        if not g or g <= 0:
            continue
        rs = {}
        for m in ("pdfsim", "hybrid"):
            for o in defaults(rows, visibility="reuse", method=m, scene=r["scene"], rpp=r["rpp"]):
                rs[m] = o["ms_frame"] / g
        if rs:
            out[("sweep rows", r["scene"], r["rpp"])] = rs
    return out


def chart(devices, mode, base):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import sweep_charts  # noqa: F401  (colours and the deterministic SVG setting)

    scenes = sorted({r["scene"] for _, rows, _ in devices for r in rows},
                    key=lambda s: sweep_plan.SCENES.index(s) if s in sweep_plan.SCENES else 99)
    fig, axes = plt.subplots(1, len(scenes), figsize=(5.6 * len(scenes), 4.4), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        for d, (label, rows, _) in enumerate(devices):
            for m in sweep_plan.METHODS:
                rs = sorted(defaults(rows, scene=scene, method=m, visibility="reuse"), key=lambda r: r["rpp"])
                if not rs:
                    continue
                ax.plot([r["smape"] for r in rs], [r["ms_frame"] for r in rs], ls=STYLES[d % len(STYLES)],
                        marker=MARKERS[d % len(MARKERS)], ms=4, lw=1.3, color=sweep_charts.COLORS.get(m, "k"),
                        label="%s, device %d" % (m, d + 1))
        ax.set_yscale("log")
        ax.set_title("%s: ms/frame against SMAPE (curves over rpp)" % scene, fontsize=9)
        ax.set_xlabel("SMAPE")
        ax.set_ylabel("ms/frame (median, log scale)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6)
    names = "\n".join("device %d: %s" % (d + 1, label) for d, (label, _, _) in enumerate(devices))
    fig.text(0.01, -0.02, names, fontsize=7, va="top")
    fig.tight_layout()
    return sweep_charts._save(fig, base)


def table(devices, mode, neighbors=()):
    lines = ["# The %s sweep on %d devices (scripts/sweep_devices.py)" % (mode, len(devices)), ""]
    for d, (label, _, _) in enumerate(devices):
        lines.append("- device %d: %s" % (d + 1, label))
    lines += ["", "## Frame time relative to geometric at equal rpp", "",
              "| device | source | scene | rpp | pdfsim / geometric | hybrid / geometric |", "|---|---|---|---|---|---|"]
    for d, (_, rows, timing) in enumerate(devices):
        for (source, scene, rpp), rs in sorted(ratios(rows, timing).items()):
            cells = ["%.3f" % rs[m] if m in rs and math.isfinite(rs[m]) else "-" for m in ("pdfsim", "hybrid")]
            lines.append("| %d | %s | %s | %g | %s | %s |" % (d + 1, source, scene, rpp, cells[0], cells[1]))
    lines += ["", "## SMAPE of the same configuration on the devices", "",
              "Same scene, size, seeds and reference samples: the images can differ only where the devices",
              "round differently, so the SMAPE should agree closely; a large gap is a device or driver",
              "problem, not a property of the method.", "",
              "| configurations on every device | largest SMAPE gap | mean SMAPE gap |", "|---|---|---|"]
    keyed = [{config_key(r): r["smape"] for r in rows} for _, rows, _ in devices]
    common = set(keyed[0]).intersection(*keyed[1:])
    gaps = [max(k[c] for k in keyed) - min(k[c] for k in keyed) for c in common]
    if gaps:
        lines.append("| %d | %.4f | %.4f |" % (len(common), max(gaps), sum(gaps) / len(gaps)))
    else:
        lines.append("| 0 | - | - |")
    if any(neighbors):
        lines += ["", "## Spatial pass over neighbours k (timed interleaved in one run per method)", "",
                  "One neighbour's cost against the same run's pass without neighbours, and how well a line in k",
                  "fits (neighbors_<mode>.csv; a device without the scaling part has no row).", "",
                  "| device | method | size | rounds | ms at k = 0 (profile) | ms per neighbour | one neighbour [95 %] | R^2 |",
                  "|---|---|---|---|---|---|---|---|"]
        for d, nrows in enumerate(neighbors):
            for n in sweep_targets.neighbors(nrows):
                f, lo, hi = n["fraction"]
                lines.append("| %d | %s | %dx%d | %s | %s | %s | %s [%s, %s] | %s |" % (
                    d + 1, n["method"], n["width"], n["height"], n["rounds"],
                    "%.3f" % n["profile"][0] if n["profile"] and n["profile"][0] is not None else "-",
                    "%.4f" % n["b"] if n["b"] is not None else "-", sweep_targets._pct(f), sweep_targets._pct(lo),
                    sweep_targets._pct(hi), "%.3f" % n["r2"] if n["r2"] is not None else "-"))
    return "\n".join(lines) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outs", nargs="*", help="sweep output folders, one per device")
    ap.add_argument("--mode", default="quick", choices=sorted(sweep_plan.MODES), help="the sweep mode of every folder")
    ap.add_argument("--charts", help="where the chart and the table go (default: the first folder's charts/)")
    ap.add_argument("--labels", help="comma-separated device names, one per folder (default: from the records)")
    a = ap.parse_args(argv)
    if len(a.outs) < 2:
        ap.error("give two or more sweep output folders (one per device), got %d" % len(a.outs))
    if len(a.outs) > len(STYLES):
        ap.error("at most %d folders" % len(STYLES))
    labels = a.labels.split(",") if a.labels else None
    if labels is not None and len(labels) != len(a.outs):
        ap.error("--labels: %d names for %d folders" % (len(labels), len(a.outs)))
    devices, neighbors = [], []
    for i, out in enumerate(a.outs):
        if not os.path.isdir(out):
            fail("%s is not a folder" % out)
        rows, timing = load(out, a.mode)
        devices.append((labels[i] if labels else device_label(out), rows, timing))
        neighbors.append(load_neighbors(out, a.mode))
    folder = a.charts or os.path.join(a.outs[0], "charts")
    os.makedirs(folder, exist_ok=True)
    files = chart(devices, a.mode, os.path.join(folder, "devices_%s_ms_vs_smape" % a.mode))
    md = os.path.join(folder, "devices_%s.md" % a.mode)
    with open(md, "w") as f:
        f.write(table(devices, a.mode, neighbors))
    for p in files + [md]:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
