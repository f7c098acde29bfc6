#!/usr/bin/python3
"""sweep_charts.py - issue 7's charts (PNG and SVG) from the sweep's CSV rows, its per-frame series
and the last-frame images of the picture runs:
  <mode>_ms_vs_smape     1. milliseconds per frame against SMAPE, per scene; one curve per method over rpp
  <mode>_smape_vs_rpp    2. SMAPE (image and contact-shadow pixels) against the shadow rays traced per pixel
  <mode>_temporal        3. animated scene: error by pixel age (disocclusion), error over frames with and
                            without the moving-light count reduction; contact scene: cold start
  <mode>_pictures        4. crops of contact shadows (contact, detail) and glossy highlights per method next to the
                            reference, and signed-error maps (L - R, one symmetric scale per scene),
                            at 1 rpp; <mode>_pictures_rpp2 the same at 2 rpp (where the darkening shows)
  <mode>_scaling         timings over pixels, neighbours and light count
A panel without data in this mode says so instead of being left out.
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sweep_plan  # noqa: E402
import sweep_targets  # noqa: E402

COLORS = {"none": "0.55", "geometric": "tab:blue", "material": "tab:green", "lin": "tab:purple",
          "pdfsim": "tab:orange", "hybrid": "tab:red"}
plt.rcParams["svg.hashsalt"] = "pdfsim-sweep"  # the same SVG for the same data


def _save(fig, base):
    files = []
    for ext in ("png", "svg"):
        path = "%s.%s" % (base, ext)
        fig.savefig(path, dpi=110, bbox_inches="tight", metadata={"Date": None} if ext == "svg" else {})
        files.append(path)
    plt.close(fig)
    return files


def _empty(ax, what):
    ax.text(0.5, 0.5, "no %s in this sweep" % what, ha="center", va="center", transform=ax.transAxes, color="0.4")
    ax.set_xticks([])
    ax.set_yticks([])


def _defaults(rows, **kw):
    return [r for r in rows if r["variant"] == "default" and r["normalization"] == "inv_m"
            and r["bias_correction"] == "off" and all(r.get(k) == v for k, v in kw.items())]


def _scenes(rows):
    order = {s: i for i, s in enumerate(sweep_plan.SCENES)}
    return sorted({r["scene"] for r in rows}, key=lambda s: order.get(s, 99))


def chart_ms_vs_smape(rows, base):
    scenes = _scenes(rows) or ["-"]
    fig, axes = plt.subplots(1, len(scenes), figsize=(5.2 * len(scenes), 4.2), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        drawn = False
        for m in sweep_plan.METHODS:
            rs = sorted(_defaults(rows, scene=scene, method=m, visibility="reuse"), key=lambda r: r["rpp"])
            if rs:
                x = [r["smape"] for r in rs]
                y = [r["ms_frame"] for r in rs]
                yerr = [[r["ms_frame"] - r["ms_frame_p25"] for r in rs], [r["ms_frame_p75"] - r["ms_frame"] for r in rs]]
                xerr = [r["smape_sd"] or 0.0 for r in rs]
                ax.errorbar(x, y, xerr=xerr, yerr=yerr, color=COLORS[m], marker="o", ms=4, lw=1.4, capsize=2, label=m)
                ax.annotate("%g" % rs[0]["rpp"], (x[0], y[0]), fontsize=7, xytext=(3, 3), textcoords="offset points")
                ax.annotate("%g rpp" % rs[-1]["rpp"], (x[-1], y[-1]), fontsize=7, xytext=(3, 3), textcoords="offset points")
                drawn = True
            for vis, marker in (("adaptive", "x"), ("none", "^")):
                for r in _defaults(rows, scene=scene, method=m, visibility=vis):
                    ax.plot(r["smape"], r["ms_frame"], marker=marker, color=COLORS[m], ms=7, ls="none")
                    drawn = True
        if not drawn:
            _empty(ax, "rows")
            continue
        ax.set_title("%s (x adaptive, ^ no visibility reuse)" % scene, fontsize=9)
        ax.set_xlabel("SMAPE (mean over seeds; bar: sd over seeds)")
        ax.set_ylabel("ms/frame (median; bar: quartiles)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, base)


def chart_smape_vs_rpp(rows, base):
    """x: the shadow rays traced per surface pixel (1..2 for the reuse modes). No visibility reuse
    traces every candidate (tens of rays) and would squash the axis: a dotted line per method."""
    scenes = _scenes(rows) or ["-"]
    fig, axes = plt.subplots(2, len(scenes), figsize=(5.0 * len(scenes), 7.4), squeeze=False)
    for col, scene in enumerate(scenes):
        for row, (field, what) in enumerate((("smape", "over the image"), ("smape_contact", "in contact shadows"))):
            ax = axes[row][col]
            drawn = False
            for m in sweep_plan.METHODS:
                rs = [r for r in sorted(_defaults(rows, scene=scene, method=m, visibility="reuse"), key=lambda r: r["rpp"])
                      if r[field] is not None]
                if rs:
                    ax.plot([r["rpp_traced"] for r in rs], [r[field] for r in rs], marker="o", ms=4, color=COLORS[m], label=m)
                    drawn = True
                for r in _defaults(rows, scene=scene, method=m, visibility="adaptive"):
                    if r[field] is not None:
                        ax.plot(r["rpp_traced"], r[field], marker="x", ms=8, color=COLORS[m], ls="none")
                        drawn = True
                for r in _defaults(rows, scene=scene, method=m, visibility="none"):
                    if r[field] is not None:
                        ax.axhline(r[field], color=COLORS[m], ls=":", lw=1.2)
                        ax.annotate("%s, no vis. reuse: %.0f rays" % (m, r["rpp_traced"]), (1.0, r[field]), fontsize=6,
                                    color=COLORS[m], xytext=(0, 2), textcoords="offset points")
                        drawn = True
            if not drawn:
                _empty(ax, "%s rows for %s" % (field, scene))
                continue
            ax.set_title("%s: SMAPE %s" % (scene, what), fontsize=9)
            ax.set_xlabel("shadow rays traced per pixel (x: adaptive)")
            ax.set_ylabel(field)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, base)


def _series_for(series, **kw):
    out = {}
    for s in series.values():
        c = s["config"]
        if all(c.get(k) == v for k, v in kw.items()) and c["normalization"] == "inv_m" and c["bias_correction"] == "off":
            out.setdefault(c["method"], {})[c["variant"]] = s
    return out


def _plot_frames(ax, s, field, **style):
    ys = s["frames"][field]
    pts = [(f, y) for f, y in enumerate(ys) if y is not None]
    if pts:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], **style)
    return bool(pts)


def chart_temporal(series, base):
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    anim = _series_for(series, scene="animated", visibility="reuse", rpp=1.0)
    ax = axes[0][0]
    drawn = False
    for m in sweep_plan.METHODS:
        s = anim.get(m, {}).get("default")
        if s and s["age"]:
            ax.plot([a["age"] for a in s["age"]], [a["smape"] for a in s["age"]], marker="o", ms=3, color=COLORS[m], label=m)
            drawn = True
    if drawn:
        ax.set_title("animated, 1 rpp: disocclusion, SMAPE by pixel age", fontsize=9)
        ax.set_xlabel("pixel age in frames (1 = disoccluded or first frame; 16 = 16+)")
        ax.set_ylabel("SMAPE (pixel-weighted over frames and seeds)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    else:
        _empty(axes[0][0], "animated series")
    for ax, field, what in ((axes[0][1], "smape", "over the image"),
                            (axes[1][0], "smape_changed", "(pixels whose reference changed)")):
        drawn = False
        for m in ("geometric", "pdfsim", "hybrid"):
            for variant, ls in (("default", "-"), ("no-lambda", "--"), ("talk", ":")):
                s = anim.get(m, {}).get(variant)
                if s:
                    lab = m if variant == "default" else "%s, %s" % (m, "lambda 0" if variant == "no-lambda" else variant)
                    drawn |= _plot_frames(ax, s, field, color=COLORS[m], ls=ls, lw=1.3, label=lab)
        if drawn:
            ax.set_title("animated, 1 rpp: %s %s" % (field, what), fontsize=9)
            ax.set_xlabel("frame")
            ax.set_ylabel(field + " (mean over seeds)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        else:
            _empty(ax, "animated series")
    ax = axes[1][1]
    cold = _series_for(series, scene="contact", visibility="reuse", rpp=1.0)
    drawn = False
    for m in sweep_plan.METHODS:
        s = cold.get(m, {}).get("default")
        if s:
            drawn |= _plot_frames(ax, s, "smape", color=COLORS[m], marker="o", ms=2.5, lw=1.2, label=m)
    if drawn:
        ax.set_title("contact (static), 1 rpp: cold start", fontsize=9)
        ax.set_xlabel("frame")
        ax.set_ylabel("SMAPE (mean over seeds)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    else:
        _empty(ax, "contact series")
    fig.tight_layout()
    return _save(fig, base)


def _tonemap(rgb):
    """The sample's PNG tone map (outputs.cpp): Reinhard, then sRGB."""
    v = np.maximum(rgb, 0.0)
    v = v / (1.0 + v)
    return np.clip(np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1 / 2.4) - 0.055), 0, 1)


def _best_window(score, ch, cw):
    """Top-left corner of the ch x cw window with the largest sum of score (integral image)."""
    ii = np.pad(score, ((1, 0), (1, 0))).cumsum(0).cumsum(1)
    s = ii[ch:, cw:] - ii[:-ch, cw:] - ii[ch:, :-cw] + ii[:-ch, :-cw]
    y, x = np.unravel_index(np.argmax(s), s.shape)
    return int(y), int(x)


def _crop_window(scene, ref_lum):
    h, w = ref_lum.shape
    ch, cw = max(4, h // 3), max(4, w // 3)
    lit = ref_lum[ref_lum > 0]
    if lit.size == 0:
        return 0, 0, ch, cw
    if scene == "glossy":
        score = (ref_lum >= np.percentile(lit, 98)).astype(float)  # the highlights
    else:
        # The trace's contact mask (0 < R < 0.5 mean), kept where a pixel is also dark against its
        # own 9 x 9 surroundings: shadows cast on a lit floor rather than a uniformly dark wall.
        mask = (ref_lum > 0) & (ref_lum < 0.5 * lit.mean())
        r = 4
        ii = np.pad(np.pad(ref_lum, r, mode="edge"), ((1, 0), (1, 0))).cumsum(0).cumsum(1)
        n = 2 * r + 1
        local = (ii[n:, n:] - ii[:-n, n:] - ii[n:, :-n] + ii[:-n, :-n]) / (n * n)
        score = (mask & (ref_lum < 0.5 * local)).astype(float)
    y, x = _best_window(score, ch, cw)
    return y, x, ch, cw


def _read_f32(path, run):
    """[h, w, 3] float32 linear RGB from the sample's raw beauty.f32 / reference.f32 (float32 RGBA
    rows, top first; the size is the run's)."""
    h, w = int(run["height"]), int(run["width"])
    a = np.fromfile(path, dtype="<f4")
    if a.size != h * w * 4:
        raise ValueError("%s: %d floats, expected %d x %d x 4" % (path, a.size, h, w))
    return a.reshape(h, w, 4)[..., :3]


def _luminance(rgb):
    """Rec. 709 luminance, as pdfsim_luminance."""
    return 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]


def chart_pictures(pictures, base, rpp=1.0):
    """pictures: [(run, folder with beauty.f32 and reference.f32)]."""
    have = {}
    for run, folder in pictures:
        b, r = os.path.join(folder, "beauty.f32"), os.path.join(folder, "reference.f32")
        if run["rpp"] == rpp and os.path.exists(b) and os.path.exists(r):
            have.setdefault(run["scene"], {})[run["method"]] = (b, r, run)
    scenes = [s for s in sweep_plan.PICTURE_SCENES if s in have]
    methods = [m for m in sweep_plan.METHODS if any(m in have[s] for s in scenes)]
    if not scenes:
        # The raw images are not committed: a fresh checkout's --charts-only keeps the committed chart.
        if all(os.path.exists("%s.%s" % (base, ext)) for ext in ("png", "svg")):
            print("note: no picture images under the sweep's pictures/; kept %s.png|svg as they are" % base)
            return []
        fig, ax = plt.subplots(figsize=(5, 2))
        _empty(ax, "picture runs")
        return _save(fig, base)
    ncol = 2 * len(scenes)
    fig, axes = plt.subplots(len(methods) + 1, ncol, figsize=(2.6 * ncol, 1.9 * (len(methods) + 1)), squeeze=False,
                             layout="constrained")
    for si, scene in enumerate(scenes):
        first = next(iter(have[scene].values()))
        ref = _read_f32(first[1], first[2])
        ref_lum = _luminance(ref)
        y, x, ch, cw = _crop_window(scene, ref_lum)
        errs = {m: _luminance(_read_f32(have[scene][m][0], have[scene][m][2])) - ref_lum for m in methods if m in have[scene]}
        scale = float(np.percentile(np.abs(np.concatenate([e.ravel() for e in errs.values()])), 99)) or 1.0
        ax = axes[0][2 * si]
        ax.imshow(_tonemap(ref[y:y + ch, x:x + cw]), interpolation="nearest")
        ax.set_title("%s reference, crop" % scene, fontsize=8)
        ax = axes[0][2 * si + 1]
        ax.imshow(_tonemap(ref), interpolation="nearest")
        ax.add_patch(plt.Rectangle((x - 0.5, y - 0.5), cw, ch, fill=False, ec="yellow", lw=1))
        ax.set_title("%s reference (crop box)" % scene, fontsize=8)
        for mi, m in enumerate(methods):
            a_crop, a_err = axes[mi + 1][2 * si], axes[mi + 1][2 * si + 1]
            if m not in have[scene]:
                _empty(a_crop, m)
                _empty(a_err, m)
                continue
            img = _read_f32(have[scene][m][0], have[scene][m][2])
            a_crop.imshow(_tonemap(img[y:y + ch, x:x + cw]), interpolation="nearest")
            a_crop.set_title("%s, %g rpp" % (m, rpp), fontsize=8)
            im = a_err.imshow(errs[m], cmap="RdBu_r", vmin=-scale, vmax=scale, interpolation="nearest")
            a_err.set_title("%s: L - R (+-%.3g)" % (m, scale), fontsize=8)
        fig.colorbar(im, ax=[axes[i][2 * si + 1] for i in range(1, len(methods) + 1)], shrink=0.5, aspect=30,
                     label="L - R (blue: too dark)")
    for row in axes:
        for ax in row:
            ax.set_xticks([])
            ax.set_yticks([])
    fig.suptitle("%g rpp, last frame, seed 1, defaults; error maps share one scale per scene (99th percentile "
                 "of |L - R|)" % rpp, fontsize=9)
    return _save(fig, base)


def chart_scaling(srows, base, nrows=()):
    """Pixels and lights: minimum ms over frames (solid; the median dotted): the short scaling runs
    on a loaded CPU device move their medians more than the shape. Neighbours: the interleaved
    series of the neighbours CSV (its within-round profile solid, the raw medians over rounds
    dotted) where the sweep has one, else the scaling rows' k."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    methods = [m for m in sweep_plan.METHODS if any(r["method"] == m for r in srows)]
    if not methods:
        for ax in axes:
            _empty(ax, "scaling rows")
        return _save(fig, base)

    def lo(r, name):
        return r.get(name + "_min") if r.get(name + "_min") is not None else r[name]

    nk_series = sweep_targets.neighbors(nrows)

    for m in methods:
        rs = [r for r in srows if r["method"] == m and r.get("variant") != "tiles"]
        tiles = [r for r in srows if r["method"] == m and r.get("variant") == "tiles"]
        if not rs:
            continue
        base_px = max((r["pixels"] for r in rs), key=lambda p: sum(1 for r in rs if r["pixels"] == p))
        k4 = [r for r in rs if r["neighbors"] == 4]
        vmode = max({r["vpls"] for r in k4}, key=lambda v: sum(1 for r in k4 if r["vpls"] == v)) if k4 else None
        size = sorted([r for r in k4 if r["vpls"] == vmode], key=lambda r: r["pixels"])
        x = [r["pixels"] for r in size]
        axes[0].plot(x, [lo(r, "ms_spatial") for r in size], marker="o", color=COLORS[m], label=m + " spatial")
        axes[0].plot(x, [lo(r, "ms_frame") for r in size], marker="s", ls="--", color=COLORS[m], label=m + " frame")
        nk = [n for n in nk_series if n["method"] == m and n["profile"] and n["profile"][0] and n["median"][0]
              and None not in n["profile"] + n["median"]]
        if nk:
            # Relative to the same run's first k (0: the pass without neighbours): separate runs sit at
            # the machine's speed of their own minute, so only their shapes compare.
            n = nk[0]
            p0, m0 = n["profile"][0], n["median"][0]
            axes[1].plot(n["k"], [v / p0 for v in n["profile"]], marker="o", color=COLORS[m],
                         label="%s (R^2 %s)" % (m, "-" if n["r2"] is None else "%.3f" % n["r2"]))
            axes[1].plot(n["k"], [v / m0 for v in n["median"]], ls=":", color=COLORS[m], alpha=0.6)
        elif not nk_series:
            ks = sorted([r for r in rs if r["pixels"] == base_px and r["vpls"] == vmode], key=lambda r: r["neighbors"])
            axes[1].plot([r["neighbors"] for r in ks], [lo(r, "ms_spatial") for r in ks], marker="o", color=COLORS[m], label=m)
            axes[1].plot([r["neighbors"] for r in ks], [r["ms_spatial"] for r in ks], ls=":", color=COLORS[m], alpha=0.6)
        vs = sorted([r for r in rs if r["pixels"] == base_px and r["neighbors"] == 4], key=lambda r: r["vpls"])
        axes[2].plot([r["vpls"] for r in vs], [lo(r, "ms_frame") for r in vs], marker="o", color=COLORS[m], label=m + " frame")
        axes[2].plot([r["vpls"] for r in vs], [lo(r, "ms_initial") for r in vs], marker="s", ls="--", color=COLORS[m],
                     label=m + " initial")
        # Presampled light tiles (variant tiles): the initial pass plus its presampling pass.
        ts = sorted([r for r in tiles if r["pixels"] == base_px and r["neighbors"] == 4 and r.get("ms_presample") is not None],
                    key=lambda r: r["vpls"])
        if ts:
            axes[2].plot([r["vpls"] for r in ts], [lo(r, "ms_initial") + lo(r, "ms_presample") for r in ts], marker="^",
                         ls="-.", color=COLORS[m], label=m + " initial + presampling, light tiles")
    axes[0].set_title("ms over pixels (k = 4)", fontsize=9)
    axes[0].set_xlabel("pixels")
    axes[1].set_title("spatial pass over neighbours k (%s)" % (
        "interleaved; dotted: raw medians" if nk_series else "dotted: median"), fontsize=9)
    axes[1].set_xlabel("k")
    axes[2].set_title("ms over the light count (k = 4)", fontsize=9)
    axes[2].set_xlabel("VPLs")
    axes[2].set_xscale("log")
    for ax in axes:
        ax.set_ylabel("ms (minimum over frames)")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    drawn = [n for n in nk_series if n["profile"] and n["profile"][0] and None not in n["profile"]]
    if drawn:
        axes[1].set_ylabel("spatial ms / its ms at k = %d (same run)" % drawn[0]["k"][0])
        axes[1].set_ylim(bottom=0.95 * min(min(v / n["profile"][0] for v in n["profile"]) for n in drawn))
    fig.tight_layout()
    return _save(fig, base)


def all_charts(rows, series, srows, pictures, folder, mode, nrows=()):
    b = lambda name: os.path.join(folder, "%s_%s" % (mode, name))  # noqa: E731
    files = chart_ms_vs_smape(rows, b("ms_vs_smape"))
    files += chart_smape_vs_rpp(rows, b("smape_vs_rpp"))
    files += chart_temporal(series, b("temporal"))
    files += chart_pictures(pictures, b("pictures"))
    files += chart_pictures(pictures, b("pictures_rpp2"), rpp=2.0)
    files += chart_scaling(srows, b("scaling"), nrows)
    return files
