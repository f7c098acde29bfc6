#!/usr/bin/python3
"""sweep_targets.py - issue 7's targets, computed from the sweep's CSV rows (sweep_<mode>.csv,
timing_<mode>.csv, scaling_<mode>.csv and neighbors_<mode>.csv), as a Markdown section: each target, its goal, the measured value, met or
missed and by how much. Missing rows (a mode without that configuration) say "not in this sweep".

"geometric" is always the geometric test with the defaults (1/M normalization, no bias correction,
variant default); "best pdfsim mode" is the pdfsim row with the lowest value among every variant,
normalization and bias correction the sweep ran for that scene and visibility mode, except the
radius variants (RADIUS_VARIANTS: a setting every method shares, compared at the same radius in
radius_table).
"""


def _pick(rows, **kw):
    return [r for r in rows if all(r.get(k) == v for k, v in kw.items())]


def _default(rows, scene, method, rpp, visibility="reuse", variant="default"):
    got = _pick(rows, scene=scene, method=method, rpp=rpp, visibility=visibility, variant=variant,
                normalization="inv_m", bias_correction="off")
    return got[0] if got else None


def _mode_name(r):
    return "%s, %s, %s" % (r["variant"], r["normalization"], r["bias_correction"])


def _ratio(a, b):
    return a / b if a is not None and b not in (None, 0) else None


def _verdict(value, goal, smaller_is_better=True):
    if value is None:
        return "not in this sweep"
    ok = value <= goal if smaller_is_better else value >= goal
    if ok:
        return "met"
    return "missed by %.3g (%.0f %% over the goal)" % (value - goal, 100.0 * (value / goal - 1.0)) if goal else "missed"


def _f(v, fmt="%.3f"):
    return "-" if v is None else fmt % v


def _pct(v):
    return "-" if v is None else "%.1f %%" % (100.0 * v)


def frame_time(rows, trows=()):
    """Per scene and rpp: pdfsim/geometric and hybrid/geometric frame-time ratios (and the spatial
    pass's), from the timing part when the sweep has one (interleaved repeats), else the main rows."""
    src = [dict(r, variant="default", normalization="inv_m", bias_correction="off", visibility="reuse")
           for r in trows] if trows else rows
    out = []
    for scene in sorted({r["scene"] for r in src}):
        for rpp in sorted({r["rpp"] for r in _pick(src, scene=scene, visibility="reuse") if r.get("rpp") is not None}):
            g = _default(src, scene, "geometric", rpp)
            for m in ("pdfsim", "hybrid"):
                x = _default(src, scene, m, rpp)
                if g and x:
                    out.append(dict(scene=scene, rpp=rpp, method=m, frame=_ratio(x["ms_frame"], g["ms_frame"]),
                                    spatial=_ratio(x["ms_spatial"], g["ms_spatial"]), ms=x["ms_frame"],
                                    frame_min=_ratio(x.get("ms_frame_min"), g.get("ms_frame_min")),
                                    ms_geo=g["ms_frame"], repeats=x.get("seeds"), sd=x.get("ms_frame_seed_sd"),
                                    source="timing part" if trows else "main part",
                                    paired_frame=x.get("frame_ratio_paired"),
                                    paired_spatial=(x.get("spatial_ratio_paired"), x.get("spatial_ratio_paired_lo"),
                                                    x.get("spatial_ratio_paired_hi")),
                                    paired_pairs=x.get("paired_pairs"),
                                    null_check=(g.get("spatial_ratio_paired"), g.get("spatial_ratio_paired_lo"),
                                                g.get("spatial_ratio_paired_hi"))))
    return out


def _interval(t):
    v, lo, hi = t
    return "-" if v is None else "%.3f [%.3f, %.3f]" % (v, lo, hi)


# Variants that change a setting every method shares (sweep_plan.VARIANTS): the spatial radius in
# pixels. They are not "modes" of a method: a method is compared with geometric at the same radius
# (radius_table), and they stay out of the best-mode targets, which compare with geometric's
# default radius.
RADIUS_VARIANTS = {"r2": 2, "r4": 4, "r8": 8, "r15": 15}
# Variants at another radius that also change a mode (the dark-history test off or everywhere, the
# visibility-change test on, the history rise off or at 3):
# kept out of the default radius's modes as well.
RADIUS_MODE_VARIANTS = {"r2-dh-off": 2, "r2-dh-all": 2, "r2-vc0": 2, "r2-vc0-dh-off": 2, "r2-rise0": 2,
                        "r2-rise3": 2}
DEFAULT_RADIUS = 30


def _modes(rows):
    return [r for r in rows if r.get("variant") not in RADIUS_VARIANTS and r.get("variant") not in RADIUS_MODE_VARIANTS]


def radius_table(rows, scene="contact"):
    """Per radius the sweep ran (the default and RADIUS_VARIANTS), 1/M, no bias correction: the
    SMAPE ratios to geometric at that radius (image and contact shadows, 1 rpp) and each method's
    contact-shadow bias at 2 rpp."""
    out = []
    for variant, radius in sorted([("default", DEFAULT_RADIUS)] + list(RADIUS_VARIANTS.items()), key=lambda v: v[1]):
        g1 = _default(rows, scene, "geometric", 1.0, variant=variant)
        if not g1 or (variant == "default" and not any(_pick(rows, scene=scene, variant=v) for v in RADIUS_VARIANTS)):
            continue
        row = dict(radius=radius, variant=variant, geometric=g1["smape"], geometric_contact=g1["smape_contact"])
        for m in ("pdfsim", "hybrid"):
            x = _default(rows, scene, m, 1.0, variant=variant)
            row[m] = x["smape"] if x else None
            row[m + "_ratio"] = _ratio(x["smape"], g1["smape"]) if x else None
            row[m + "_contact_ratio"] = _ratio(x["smape_contact"], g1["smape_contact"]) if x else None
        for m in ("geometric", "pdfsim", "hybrid"):
            x = _default(rows, scene, m, 2.0, variant=variant)
            row[m + "_bias2"] = x["bias_contact"] if x else None
        out.append(row)
    return out


def contact_quality(rows):
    return scene_quality(rows, "contact")


def scene_quality(rows, scene, variant="default"):
    """The quality targets on one scene at 1 rpp: the best pdfsim mode's SMAPE over the image and in
    the contact shadows, and the hybrid's, each against geometric's. At the default radius the
    modes are every variant but the radius variants; at a radius variant, the modes run at it."""
    rows = _modes(rows) if variant == "default" else _pick(rows, variant=variant)
    c = _pick(rows, scene=scene, visibility="reuse", rpp=1.0)
    g = _default(rows, scene, "geometric", 1.0, variant=variant)
    res = {}
    if not g:
        return res
    pd = [r for r in c if r["method"] == "pdfsim"]
    hy = [r for r in c if r["method"] == "hybrid"]
    if pd:
        best = min(pd, key=lambda r: r["smape"])
        res["pdfsim_image"] = (_ratio(best["smape"], g["smape"]), _mode_name(best), best["smape"], g["smape"])
        inside = [r for r in pd if r["smape_contact"] is not None]
        if inside and g["smape_contact"] is not None:
            best = min(inside, key=lambda r: r["smape_contact"])
            res["pdfsim_contact"] = (_ratio(best["smape_contact"], g["smape_contact"]), _mode_name(best),
                                     best["smape_contact"], g["smape_contact"])
    # The image readings without the pixels whose reference is 0 (smape_lit; absent in old records).
    for m in ("pdfsim", "hybrid"):
        x = _default(rows, scene, m, 1.0, variant=variant)
        if x and x.get("smape_lit") is not None and g.get("smape_lit"):
            res[m + "_lit"] = (_ratio(x["smape_lit"], g["smape_lit"]), _mode_name(x), x["smape_lit"], g["smape_lit"])
    h = _default(rows, scene, "hybrid", 1.0, variant=variant)
    if h:
        res["hybrid_image"] = (_ratio(h["smape"], g["smape"]), _mode_name(h), h["smape"], g["smape"])
    if hy:
        best = min(hy, key=lambda r: r["smape"])
        res["hybrid_image_best"] = (_ratio(best["smape"], g["smape"]), _mode_name(best), best["smape"], g["smape"])
    return res


def contact_bias(rows):
    rows = _modes(rows)
    g = _default(rows, "contact", "geometric", 2.0)
    if not g or g["bias_contact"] is None:
        return {}
    res = {"geometric": g["bias_contact"]}
    c = [r for r in _pick(rows, scene="contact", visibility="reuse", rpp=2.0) if r["bias_contact"] is not None]
    for m in ("pdfsim", "hybrid"):
        d = _default(rows, "contact", m, 2.0)
        if d and d["bias_contact"] is not None:
            res[m] = (abs(d["bias_contact"]) / abs(g["bias_contact"]) if g["bias_contact"] else None,
                      _mode_name(d), d["bias_contact"])
        ms = [r for r in c if r["method"] == m]
        if ms:
            best = min(ms, key=lambda r: abs(r["bias_contact"]))
            res[m + "_best"] = (abs(best["bias_contact"]) / abs(g["bias_contact"]) if g["bias_contact"] else None,
                                _mode_name(best), best["bias_contact"])
    return res


# The history rise ratio at the talk's radius share (sweep_plan's r2-rise0, r2 and r2-rise3): the
# bright bias the lobe methods show at 2 rpp is mostly the rise's (docs/results.md "Targets").
RISE_VARIANTS_R2 = (("r2-rise0", 0), ("r2", 2), ("r2-rise3", 3))


def darkening_by_rise(rows, scene):
    """The darkening target at 2 rpp at 2 px, per history rise ratio: each method's bias_contact
    against geometric's at the same radius and rise ratio (1/M, no bias correction). A list of
    dicts, one per rise ratio the sweep ran with a geometric row."""
    out = []
    for variant, ratio in RISE_VARIANTS_R2:
        g = _default(rows, scene, "geometric", 2.0, variant=variant)
        if not g or g["bias_contact"] is None:
            continue
        e = {"rise": ratio, "variant": variant, "geometric": g["bias_contact"]}
        for m in ("pdfsim", "hybrid"):
            d = _default(rows, scene, m, 2.0, variant=variant)
            if d and d["bias_contact"] is not None:
                e[m] = (d["bias_contact"], abs(d["bias_contact"]) / abs(g["bias_contact"]) if g["bias_contact"] else None)
        out.append(e)
    return out if len(out) > 1 else []


def hybrid_break_even(rows):
    g2 = _default(rows, "contact", "geometric", 2.0)
    if not g2:
        return None, None, []
    curve = []
    for r in sorted(_pick(rows, scene="contact", method="hybrid", visibility="reuse", variant="default",
                          normalization="inv_m", bias_correction="off"), key=lambda r: r["rpp"]):
        curve.append((r["rpp"], r["smape"]))
    reach = next((rpp for rpp, s in curve if s <= g2["smape"]), None)
    return reach, g2["smape"], curve


def _fit(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return None, None, None
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    ss = sum((y - my) ** 2 for y in ys)
    r2 = 1.0 - sum((y - a - b * x) ** 2 for x, y in zip(xs, ys)) / ss if ss > 0 else 1.0
    return a, b, r2


def _min_or_median(r, name):
    v = r.get(name + "_min")
    return v if v is not None else r.get(name)


def scaling(srows):
    """Per method: spatial ms per pixel over sizes, linear fit of spatial ms over k, frame ms over
    lights; all from the minimum over frames (ms_*_min; the median where a row has none): the
    scaling runs are short and a loaded machine moves their medians more than the shape. `paired`:
    per size, the spatial pass against geometric's timed in one submission (rows that have it)."""
    out = []
    base = {}
    # Rows of the "tiles" variant (presampled light tiles) form their own light-count series;
    # every other series is the default's (older CSVs have no variant column: default).
    def is_tiles(r):
        return r.get("variant") == "tiles"
    for m in sorted({r["method"] for r in srows}):
        rs_all = _pick(srows, method=m)
        rs = [r for r in rs_all if not is_tiles(r)]
        if not rs:
            continue
        # The size series: k = 4 and the most common light count, over pixels.
        ks = [r for r in rs if r["neighbors"] == 4]
        vmode = max({r["vpls"] for r in ks}, key=lambda v: sum(1 for r in ks if r["vpls"] == v)) if ks else None
        sizes = sorted([r for r in ks if r["vpls"] == vmode], key=lambda r: r["pixels"])
        per_px = [(r["pixels"], _min_or_median(r, "ms_spatial") / r["pixels"] * 1e6,
                   _min_or_median(r, "ms_frame") / r["pixels"] * 1e6) for r in sizes if r["ms_spatial"]]
        base_px = max((r["pixels"] for r in rs), key=lambda p: sum(1 for r in rs if r["pixels"] == p))
        kr = sorted({r["neighbors"]: r for r in rs if r["pixels"] == base_px and r["vpls"] == vmode}.values(),
                    key=lambda r: r["neighbors"])
        fit = _fit([r["neighbors"] for r in kr], [_min_or_median(r, "ms_spatial") for r in kr]) if len(kr) > 2 else (None, None, None)
        vr = sorted([r for r in rs if r["pixels"] == base_px and r["neighbors"] == 4], key=lambda r: r["vpls"])
        # The same sizes' spatial pass against geometric's, timed in one submission (pairs): what a
        # method adds per pixel to geometric's cost, free of the minute each separate run ran in.
        paired = [(r["pixels"], r.get("spatial_ratio_paired"), r.get("spatial_ratio_paired_lo"),
                   r.get("spatial_ratio_paired_hi")) for r in sizes if r.get("spatial_ratio_paired") is not None]
        # With light tiles: (lights, frame, initial, presample) at the same size and k.
        tr = sorted([r for r in rs_all if is_tiles(r) and r["pixels"] == base_px and r["neighbors"] == 4],
                    key=lambda r: r["vpls"])
        out.append(dict(method=m, per_px=per_px, paired=paired,
                        k=[(r["neighbors"], _min_or_median(r, "ms_spatial")) for r in kr], fit=fit,
                        vpls=[(r["vpls"], _min_or_median(r, "ms_frame"), _min_or_median(r, "ms_initial")) for r in vr],
                        tiles=[(r["vpls"], _min_or_median(r, "ms_frame"), _min_or_median(r, "ms_initial"),
                                _min_or_median(r, "ms_presample")) for r in tr],
                        # Medians over every frame of the repeats: a second reading of the same runs
                        # for the tiles' comparison, less moved by one lucky frame.
                        median_initial=[(r["vpls"], r.get("ms_initial")) for r in vr],
                        tiles_median=[(r["vpls"], r.get("ms_initial"), r.get("ms_presample")) for r in tr]))
        base[m] = base_px
    return out


# "Linear in neighbours" is read as: a straight line in k explains at least this share of the
# variance of the within-round profile (R^2). A judgement of this project, not a number of the talk.
NEIGHBOR_R2_GOAL = 0.95


def neighbors(nrows):
    """Per method (its first configuration and seed): the interleaved k = 0..8 series of the
    neighbours CSV and the run's own line through it."""
    out = []
    for m in dict.fromkeys(r["method"] for r in nrows):
        rs = [r for r in nrows if r["method"] == m]
        first = rs[0]
        rs = sorted([r for r in rs if r["config"] == first["config"] and r["seed"] == first["seed"]],
                    key=lambda r: r["neighbors"])
        out.append(dict(method=m, width=first["width"], height=first["height"], rounds=first["rounds"],
                        k=[r["neighbors"] for r in rs], profile=[r["ms_spatial_profile"] for r in rs],
                        median=[r["ms_spatial_median"] for r in rs], a=first["intercept_ms"], b=first["per_neighbor_ms"],
                        r2=first["r2"], max_residual_fraction=first["max_residual_fraction"],
                        fraction=(first["per_neighbor_fraction"], first["per_neighbor_fraction_lo"],
                                  first["per_neighbor_fraction_hi"])))
    return out


def _radius_section(rows, scene):
    rt = radius_table(rows, scene)
    if not rt:
        return []
    L = ["", "## The spatial radius (%s, 1/M, no bias correction; each method against geometric at the same radius)" % scene, "",
         "The default radius, %d px, is the value for 1080p; at this sweep's size it spans a far larger share" % DEFAULT_RADIUS,
         "of the image. The targets above use the default; here the same ratios at the radii the sweep ran.", "",
         "| radius px | geometric SMAPE | pdfsim / geometric | hybrid / geometric | pdfsim / geometric, contact shadows "
         "| hybrid / geometric, contact shadows | bias_contact at 2 rpp: geometric, pdfsim, hybrid |",
         "|---|---|---|---|---|---|---|"]
    for r in rt:
        L.append("| %d | %s | %s | %s | %s | %s | %s, %s, %s |" % (
            r["radius"], _f(r["geometric"], "%.4f"), _f(r["pdfsim_ratio"]), _f(r["hybrid_ratio"]),
            _f(r["pdfsim_contact_ratio"]), _f(r["hybrid_contact_ratio"]), _f(r["geometric_bias2"], "%+.4f"),
            _f(r["pdfsim_bias2"], "%+.4f"), _f(r["hybrid_bias2"], "%+.4f")))
    return L


def _quality_table(q):
    # The *_lit rows are readings beside the issue's targets (the defaults' SMAPE without the
    # pixels whose reference is 0), not targets: no goal, no verdict.
    L = ["| target | goal | measured | mode | SMAPE (method / geometric) | verdict |", "|---|---|---|---|---|---|"]
    for key, name, goal in (("pdfsim_image", "best pdfsim mode, SMAPE over the image", 0.55),
                            ("pdfsim_contact", "best pdfsim mode, SMAPE inside the contact-shadow pixels", 0.25),
                            ("hybrid_image", "hybrid (defaults), SMAPE over the image", 0.7),
                            ("hybrid_image_best", "best hybrid mode, SMAPE over the image", 0.7),
                            ("pdfsim_lit", "reading: pdfsim (defaults), SMAPE over the pixels the reference lights (R > 0)", None),
                            ("hybrid_lit", "reading: hybrid (defaults), SMAPE over the pixels the reference lights (R > 0)", None)):
        v = q.get(key)
        if goal is None:
            if v:
                L.append("| %s | - | %.3f x | %s | %.4f / %.4f | - (a reading, not a target) |" % (name, v[0], v[1], v[2], v[3]))
        elif v:
            L.append("| %s | <= %.2f x geometric | %.3f x | %s | %.4f / %.4f | %s |" % (
                name, goal, v[0], v[1], v[2], v[3], _verdict(v[0], goal)))
        else:
            L.append("| %s | <= %.2f x geometric | - | - | - | not in this sweep |" % (name, goal))
    return L


def markdown(rows, srows, trows=(), nrows=()):
    L = ["# Issue 7 targets, measured in this sweep", "",
         "Generated by scripts/sweep.py from the CSV next to this file; geometric = the geometric test with the",
         "defaults (1/M, no bias correction); ratios are method / geometric at the same scene and rpp.", ""]
    ft = frame_time(rows, trows)
    L += ["## Frame time at equal rpp (goal: ratio <= 1.01; the talk: 7.72 / 7.52 = 1.027)", "",
          "From the %s; ms/frame: median over the frames after warm-up of every repeat; sd: of the repeats' medians;" % (
              ft[0]["source"] if ft else "-"),
          "min ratio: of the fastest frames; paired: each run's spatial pass timed against the geometric heuristic's",
          "on the same inputs, interleaved in one submission (geometric mean of the pairs' ratios, 95 % interval),",
          "and the frame ratio that difference gives (the heuristics differ only in the spatial pass). The verdict",
          "reads the paired frame ratio where the sweep has it, else the median ratio.", "",
          "| scene | rpp | method | repeats | ms/frame (sd) | geometric ms/frame | frame ratio | min ratio | spatial-pass ratio "
          "| paired spatial ratio [95 %] | paired frame ratio | verdict |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in ft:
        verdict_of = r["paired_frame"] if r["paired_frame"] is not None else r["frame"]
        L.append("| %s | %g | %s | %s | %s (%s) | %s | %s | %s | %s | %s | %s | %s |" % (
            r["scene"], r["rpp"], r["method"], r["repeats"], _f(r["ms"], "%.2f"), _f(r["sd"], "%.2f"),
            _f(r["ms_geo"], "%.2f"), _f(r["frame"]), _f(r["frame_min"]), _f(r["spatial"]), _interval(r["paired_spatial"]),
            _f(r["paired_frame"], "%.4f"), _verdict(verdict_of, 1.01)))
    if not ft:
        L.append("| not in this sweep | | | | | | | | | | | |")
    checks = sorted({(r["scene"], r["rpp"], r["null_check"]) for r in ft if r["null_check"][0] is not None})
    if checks:
        L += ["", "Null check, geometric timed against itself the same way (should hold 1): " + "; ".join(
            "%s %g rpp %s" % (sc, rpp, _interval(t)) for sc, rpp, t in checks) + "."]
    L += ["", "## Contact scene, 1 rpp with visibility reuse", ""] + _quality_table(contact_quality(rows))
    # The detailed scene (docs/scenes.md): the same targets, at the default radius and at each radius
    # variant it ran (e.g. 2 px at 128 wide: the talk's share of the image, 30 px at 1920).
    detail = [(v, scene_quality(rows, "detail", v)) for v in ["default"] + sorted(RADIUS_VARIANTS, key=RADIUS_VARIANTS.get)]
    for v, q in detail:
        if q:
            L += ["", "## Detail scene, 1 rpp with visibility reuse, radius %d px (the same goals as contact's)" % (
                RADIUS_VARIANTS.get(v, DEFAULT_RADIUS)), ""] + _quality_table(q)
    b = contact_bias(rows)
    L += ["", "## Darkening inside the contact shadows at 2 rpp (goal: |bias| <= 0.25 x geometric's)", ""]
    if b:
        L += ["geometric's bias_contact: %+.4f (sum(L - R) / sum(R) over the contact-shadow pixels)." % b["geometric"], "",
              "| method | mode | bias_contact | abs / geometric's | verdict |", "|---|---|---|---|---|"]
        for key in ("pdfsim", "pdfsim_best", "hybrid", "hybrid_best"):
            if key in b:
                v = b[key]
                L.append("| %s | %s | %+.4f | %s | %s |" % (key.replace("_best", " (best mode)"), v[1], v[2], _f(v[0]),
                                                          _verdict(v[0], 0.25)))
    else:
        L.append("not in this sweep")
    for scene in ("contact", "detail"):
        dr = darkening_by_rise(rows, scene)
        if not dr:
            continue
        L += ["", "## Darkening at 2 rpp at 2 px (the talk's radius share), %s, by history rise ratio" % scene, "",
              "Each method against geometric at the same radius and rise ratio (0: the rise off, the talk's temporal",
              "merge; 2: the default); goal: |bias| <= 0.25 x geometric's.", "",
              "| rise ratio | geometric bias_contact | pdfsim | abs / geometric's | verdict | hybrid | abs / geometric's | verdict |",
              "|---|---|---|---|---|---|---|---|"]
        for e in dr:
            cells = []
            for m in ("pdfsim", "hybrid"):
                v = e.get(m)
                cells += ["%+.4f" % v[0], _f(v[1]), _verdict(v[1], 0.25)] if v else ["-", "-", "-"]
            L.append("| %d (`%s`) | %+.4f | %s |" % (e["rise"], e["variant"], e["geometric"], " | ".join(cells)))
    for scene in ("contact", "detail"):
        L += _radius_section(rows, scene)
    reach, g2, curve = hybrid_break_even(rows)
    L += ["", "## Smallest rpp at which the hybrid reaches geometric's SMAPE at 2 rpp (goal <= 1.25)", ""]
    if g2 is None:
        L.append("not in this sweep")
    else:
        L.append("geometric at 2 rpp: SMAPE %.4f; hybrid: %s." % (g2, ", ".join("%g rpp %.4f" % c for c in curve)))
        L.append("")
        L.append("Result: %s; %s." % ("%g rpp" % reach if reach is not None else "not reached at any rpp up to 2",
                                      _verdict(reach, 1.25) if reach is not None else "missed"))
    sc = scaling(srows)
    L += ["", "## Scaling (timings only; goal: linear in pixels and neighbours, flat in light count)", "",
          "Minimum ms over the frames after warm-up (see sweep_targets.scaling). \"paired\": each image size's",
          "runs timed their spatial pass against the geometric heuristic's in one submission (geometric mean",
          "of the pairs over the repeats, 95 %): a method's cost per pixel against geometric's at that size.", ""]
    if not sc:
        L.append("not in this sweep")
    for s in sc:
        if s["per_px"]:
            L.append("- %s, spatial pass ns per pixel over %s: %s (frame: %s)" % (
                s["method"], ", ".join("%d px" % p for p, _, _ in s["per_px"]),
                ", ".join("%.1f" % v for _, v, _ in s["per_px"]), ", ".join("%.1f" % v for _, _, v in s["per_px"])))
        if s["paired"]:
            rs = [v for _, v, _, _ in s["paired"]]
            L.append("- %s, spatial pass / geometric's in the same submission (paired) over %s: %s; largest / smallest %.3f" % (
                s["method"], ", ".join("%d px" % p for p, _, _, _ in s["paired"]),
                ", ".join(_interval((v, lo, hi)) for _, v, lo, hi in s["paired"]), max(rs) / min(rs)))
        if s["fit"][0] is not None and len(s["k"]) > 2:
            L.append("- %s, spatial ms over k = %s (separate runs): %s; least squares %.3f + %.3f k ms, R^2 = %.3f" % (
                s["method"], ",".join(str(k) for k, _ in s["k"]), ", ".join("%.2f" % v for _, v in s["k"]),
                s["fit"][0], s["fit"][1], s["fit"][2]))
        if len(s["vpls"]) > 1:
            lo, hi = s["vpls"][0], s["vpls"][-1]
            L.append("- %s, frame ms over %s lights: %s (initial pass: %s); %d -> %d lights: x%.3f" % (
                s["method"], ", ".join("%d" % v for v, _, _ in s["vpls"]), ", ".join("%.2f" % f for _, f, _ in s["vpls"]),
                ", ".join("%.2f" % i for _, _, i in s["vpls"]), lo[0], hi[0], hi[1] / lo[1]))
        if len(s["tiles"]) > 1 and all(t[2] is not None and t[3] is not None for t in s["tiles"]):
            lo, hi = s["tiles"][0], s["tiles"][-1]
            L.append("- %s with presampled light tiles (variant tiles), frame ms over %s lights: %s (initial pass: %s; "
                     "presampling: %s; the two: %s); %d -> %d lights: frame x%.3f, initial + presampling x%.3f" % (
                         s["method"], ", ".join("%d" % t[0] for t in s["tiles"]), ", ".join("%.2f" % t[1] for t in s["tiles"]),
                         ", ".join("%.2f" % t[2] for t in s["tiles"]), ", ".join("%.2f" % t[3] for t in s["tiles"]),
                         ", ".join("%.2f" % (t[2] + t[3]) for t in s["tiles"]), lo[0], hi[0], hi[1] / lo[1],
                         (hi[2] + hi[3]) / (lo[2] + lo[3])))
            med = [t for t in s["tiles_median"] if t[1] is not None and t[2] is not None]
            base_med = [v for v in s["median_initial"] if v[1] is not None]
            if len(med) > 1 and len(base_med) > 1:
                L.append("- %s, medians over all frames: initial pass without tiles %s; with tiles %s, presampling %s, "
                         "the two %s; %d -> %d lights: x%.3f without, x%.3f with (initial + presampling)" % (
                             s["method"], ", ".join("%.2f" % v for _, v in base_med), ", ".join("%.2f" % t[1] for t in med),
                             ", ".join("%.2f" % t[2] for t in med), ", ".join("%.2f" % (t[1] + t[2]) for t in med),
                             med[0][0], med[-1][0], base_med[-1][1] / base_med[0][1],
                             (med[-1][1] + med[-1][2]) / (med[0][1] + med[0][2])))
    ns = neighbors(nrows)
    if ns:
        L += ["", "Neighbours, timed interleaved (the sample's --neighbor-scaling-timing: every k = 0..8 in each round",
              "of one submission; the profile takes each round's level out, so a change of the machine's speed",
              "does not bend it). Goal read as: a line in k explains >= %g of the profile's variance (R^2)." % NEIGHBOR_R2_GOAL,
              "The methods' runs are separate processes, each at the machine's speed of its own minute: compare",
              "their shapes (the share one neighbour adds), not their levels.", ""]
        for n in ns:
            f, lo, hi = n["fraction"]
            L.append("- %s at %dx%d, %s rounds: spatial ms over k = %s: %s (raw medians %s); line %s + %s k ms, R^2 %s, "
                     "largest residual %s of its rise; one neighbour = %s of the pass without neighbours [%s, %s]; %s" % (
                         n["method"], n["width"], n["height"], n["rounds"], ",".join(str(k) for k in n["k"]),
                         ", ".join(_f(v, "%.2f") for v in n["profile"]), ", ".join(_f(v, "%.2f") for v in n["median"]),
                         _f(n["a"], "%.2f"), _f(n["b"], "%.3f"), _f(n["r2"], "%.3f"), _pct(n["max_residual_fraction"]),
                         _pct(f), _pct(lo), _pct(hi),
                         "linear" if n["r2"] is not None and n["r2"] >= NEIGHBOR_R2_GOAL else "not linear by that reading"))
    return "\n".join(L) + "\n"
