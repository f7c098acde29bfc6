#!/usr/bin/python3
"""sweep_plan.py - what scripts/sweep.py runs: the modes (tiny, quick, study, full), their groups of
configurations, the variants (named knob sets of the sample) and each run's command line and key.

A run is one sample invocation: a configuration (everything but the seed) at one seed. A group is a
cross product of lists; a mode is a list of groups plus a timing part and a scaling part (both
timings only, no trace). The timing part repeats geometric, pdfsim and hybrid at equal rpp in an
interleaved order (repeat, rpp, method), so that a change of the machine's load over the sweep
falls on every method alike: the frame-time ratios are read from it. Each timing run also times
its spatial pass against the geometric heuristic's on the same inputs, interleaved in one
submission (`paired` pairs, the sample's --paired-spatial-timing): the heuristics differ only in
that pass, so this paired ratio resolves what the separate runs' frame times cannot on a shared CPU.
The scaling part's image-size runs time their spatial pass the same way (_scaling_runs).
"""
import hashlib
import itertools
import json

METHODS = ["none", "geometric", "material", "lin", "pdfsim", "hybrid"]
SCENES = ["contact", "glossy", "materials", "animated", "detail"]  # the sample's built-in scenes
# The scenes chart 4 shows (sweep_charts.chart_pictures), in its column order: contact shadows
# (contact, detail), then highlights (glossy).
PICTURE_SCENES = ("contact", "detail", "glossy")
NORMALIZATIONS = ["inv_m", "pairwise", "pairwise_soft"]
BIAS_CORRECTIONS = ["off", "ray_traced"]
RPPS = [1.0, 1.25, 1.5, 1.75, 2.0]

# Visibility modes: (visibility, rpp asked). reuse = the initial sample's shadow ray reused plus the
# final ray for (rpp - 1) of the pixels; adaptive = final rays first to pixels with a lobe history
# shorter than 5 frames (the sample's --adaptive), at rpp 1 so that only disocclusions pay;
# none = --no-visibility-reuse (visibility inside every resampled target, the talk's many-ray mode).
VIS_REUSE = [("reuse", r) for r in RPPS]
VIS_ALL = VIS_REUSE + [("adaptive", 1.0), ("none", 1.0)]

# Variants: the sample's knobs (docs: /tmp contract, integration_samples/vulkan_gbuffer --help) that
# name an alternative to a default, and the methods each one changes (a knob that a method ignores
# would only repeat that method's default run).
VARIANTS = {
    "default": ([], METHODS),
    # The talk counts the hybrid's history by the reservoir's M (N0 = 20 candidates) and, as RTXDI,
    # keeps a temporal history of 20; the SDK default counts lobe frames (docs/math.md s.8) with
    # N0 = 4 and a history cap of 4 (docs/results.md "Shorter histories").
    "talk": (["--hybrid-count", "reservoir", "--n0", "20", "--history-cap", "20"], ["hybrid"]),
    # The SDK's defaults before the shorter history: lobe count, N0 = 20, history cap 20.
    "before": (["--n0", "20", "--history-cap", "20"], ["hybrid"]),
    # RTXDI's temporal history cap of 20 with every other default.
    "h20": (["--history-cap", "20"], ["geometric", "pdfsim", "hybrid"]),
    "n0-8": (["--n0", "8"], ["hybrid"]),
    # The moving-light count reduction off (lambda = 0): chart 3's comparison on the animated scene.
    "no-lambda": (["--moving-light-lambda", "0"], ["pdfsim", "hybrid"]),
    "hard": (["--acceptance", "hard"], ["pdfsim", "hybrid"]),
    "independent": (["--estimator-sample", "independent"], ["pdfsim", "hybrid"]),
    # The visibility-change test on (factor 0: a detected change restarts the lobe; off by default).
    "vc0": (["--visibility-change-factor", "0"], ["hybrid"]),
    # The history rise (no ray; default ratio 2, every method): "rise0" turns it off (the talk's
    # temporal merge), "rise1.5" and "rise3" bracket the default (docs/math.md s.7 "History rise").
    "rise0": (["--history-rise-ratio", "0"], ["geometric", "pdfsim", "hybrid"]),
    "rise1.5": (["--history-rise-ratio", "1.5"], ["hybrid"]),
    "rise3": (["--history-rise-ratio", "3"], ["hybrid"]),
    # The dark-history test (default on under the lobe heuristics: PDFSIM_VISIBILITY_REUSE_DARK_HISTORY,
    # docs/math.md s.7): "dh-off" is the merge without it (the talk's, and this study before it),
    # "dh-all" runs it under the geometric test too; "r2-" the same at the talk's radius share.
    "dh-off": (["--dark-history-test", "off"], ["pdfsim", "hybrid"]),
    "dh-all": (["--dark-history-test", "all"], ["geometric"]),
    "r2-dh-off": (["--radius", "2", "--dark-history-test", "off"], ["pdfsim", "hybrid"]),
    "r2-dh-all": (["--radius", "2", "--dark-history-test", "all"], ["geometric"]),
    # The spatial radius (default 30 px, the value for 1080p: params.h). At the study's 128x72 it
    # spans a quarter of the image width, 15 times its share of a 1920-pixel-wide image (30 px
    # there is 2 px here), so each method is also run nearer that share. A setting every method
    # shares: the targets compare methods at the same radius (sweep_targets.RADIUS_VARIANTS).
    "r2": (["--radius", "2"], ["geometric", "pdfsim", "hybrid"]),
    "r4": (["--radius", "4"], ["geometric", "pdfsim", "hybrid"]),
    "r8": (["--radius", "8"], ["geometric", "pdfsim", "hybrid"]),
    "r15": (["--radius", "15"], ["geometric", "pdfsim", "hybrid"]),
    # Presampled light tiles (the sample's --light-tiles; 128 tiles of 1024 VPLs, the defaults of
    # the method's authors' code, docs/sources.md): the initial pass reads one tile per 8x8 block
    # instead of the whole light set. The scaling part's light-count series runs it (`tiles`).
    "tiles": (["--light-tiles", "128"], ["geometric", "pdfsim", "hybrid"]),
    # The visibility-change test (`vc0`) at the talk's radius share, with and without the
    # dark-history test (docs/results.md "Stability where the methods fail").
    "r2-vc0": (["--radius", "2", "--visibility-change-factor", "0"], ["hybrid"]),
    "r2-vc0-dh-off": (["--radius", "2", "--visibility-change-factor", "0", "--dark-history-test", "off"], ["hybrid"]),
    # The history rise off and at 3 at the talk's radius share (every method uses the rise; each is
    # compared with geometric at the same ratio, sweep_targets.darkening_by_rise).
    "r2-rise0": (["--radius", "2", "--history-rise-ratio", "0"], ["geometric", "pdfsim", "hybrid"]),
    "r2-rise3": (["--radius", "2", "--history-rise-ratio", "3"], ["geometric", "pdfsim", "hybrid"]),
}

# presample: the light tiles' pass (variant "tiles" only; absent from the other runs' records).
PASSES = ["gbuffer", "initial", "temporal", "spatial", "shade", "presample"]


def group(scenes, methods, vis, variants=("default",), norms=("inv_m",), bcs=("off",), **over):
    return dict(scenes=list(scenes), methods=list(methods), vis=list(vis), variants=list(variants),
                norms=list(norms), bcs=list(bcs), over=over)


def _modes():
    three = ["geometric", "pdfsim", "hybrid"]
    tiny = dict(
        width=64, height=48, frames=4, warmup=1, seeds=[1], trace=16, vpls=4096,
        groups=[group(["contact", "animated"], three, [("reuse", 1.0), ("reuse", 2.0)])],
        scaling=dict(scene="contact", methods=["hybrid"], frames=3, warmup=1, vpls=4096,
                     sizes=[(32, 24), (64, 48)], neighbor_rounds=2, vpl_counts=[4096], base=(64, 48), paired=2,
                     tiles=["hybrid"]),
        timing=dict(scene="contact", methods=["geometric", "hybrid"], rpps=[1.0], repeats=2, frames=4, warmup=1,
                    vpls=4096, paired=4))
    quick = dict(
        width=96, height=54, frames=12, warmup=2, seeds=[1], trace=128, vpls=None,
        groups=[
            group(["contact"], METHODS, VIS_ALL),
            group(["contact"], ["geometric", "hybrid"], [("reuse", 1.0)], norms=NORMALIZATIONS, bcs=BIAS_CORRECTIONS),
            group(["contact"], ["hybrid"], [("reuse", 1.0)], variants=["talk"]),
            group(["animated"], METHODS, [("reuse", 1.0)]),
            group(["animated"], ["pdfsim", "hybrid"], [("reuse", 1.0)], variants=["no-lambda"]),
            group(["glossy"], METHODS, [("reuse", 1.0)]),
            group(["contact"], three, [("reuse", 1.0)], variants=["r4"]),
        ],
        scaling=dict(scene="contact", methods=["geometric", "hybrid"], frames=6, warmup=2, vpls=None,
                     sizes=[(48, 27), (96, 54), (192, 108)], neighbor_rounds=18,
                     vpl_counts=[1000, 100000, None], base=(96, 54), paired=4, tiles=["hybrid"]),
        timing=dict(scene="contact", methods=three, rpps=[1.0, 2.0], repeats=2, frames=12, warmup=4, vpls=None, paired=10))
    # docs/results.md: about 30-40 minutes of lavapipe on 2 shared cores. 32 frames with 16 of warm-up:
    # the talk's and the previous default's N0 = 20 need about 20 frames to lean on the PDF similarity.
    study = dict(
        width=128, height=72, frames=32, warmup=16, seeds=[1, 2], trace=512, vpls=None,
        groups=[
            group(["contact"], METHODS, VIS_ALL),
            group(["contact"], three, [("reuse", 1.0), ("reuse", 2.0)], norms=NORMALIZATIONS, bcs=BIAS_CORRECTIONS,
                  seeds=[1]),
            group(["contact"], ["geometric", "pdfsim", "hybrid"], [("reuse", 1.0)],
                  variants=["talk", "before", "h20", "n0-8", "hard", "independent", "vc0", "rise0", "rise1.5", "rise3",
                            "dh-off", "dh-all"]),
            group(["contact"], three, [("reuse", 1.0), ("reuse", 2.0)], variants=["r2", "r4", "r8", "r15"]),

            group(["animated"], three, [("reuse", 1.0)], variants=["r2", "r4"]),
            group(["glossy"], three, [("reuse", 1.0)], variants=["r2", "r4"], seeds=[1]),
            group(["animated"], METHODS, [("reuse", 1.0)]),
            group(["animated"], ["geometric", "hybrid"], [("adaptive", 1.0)]),
            group(["animated"], ["geometric", "pdfsim", "hybrid"], [("reuse", 1.0)], variants=["no-lambda", "talk", "before", "h20", "vc0", "rise0", "rise1.5", "rise3", "dh-off", "dh-all"]),
            group(["glossy"], METHODS, [("reuse", 1.0)], seeds=[1]),
            group(["glossy"], ["geometric", "hybrid"], [("reuse", 1.0)], seeds=[1],
                  variants=["vc0", "rise0", "rise1.5", "rise3", "dh-off", "dh-all"]),
            # The detailed scene (docs/scenes.md): the contact targets at the default radius and at
            # 2 px, the talk's share of the image at 128 wide, with every normalization there.
            group(["detail"], METHODS, [("reuse", 1.0), ("reuse", 2.0)]),
            group(["detail"], three, [("reuse", 1.0), ("reuse", 2.0)], variants=["r2", "r2-dh-off", "r2-dh-all"]),
            group(["contact", "animated", "detail"], ["hybrid"], [("reuse", 1.0)], variants=["r2-vc0", "r2-vc0-dh-off"]),
            group(["detail", "contact"], three, [("reuse", 1.0), ("reuse", 2.0)], variants=["r2-rise0", "r2-rise3"]),
            group(["animated"], three, [("reuse", 1.0)], variants=["r2-rise0", "r2-rise3"]),
            group(["glossy"], three, [("reuse", 1.0)], variants=["r2-rise0", "r2-rise3"], seeds=[1]),
            group(["glossy"], ["hybrid"], [("reuse", 1.0)], variants=["r2-vc0", "r2-vc0-dh-off"], seeds=[1]),
            group(["detail"], three, [("reuse", 1.0)], variants=["default", "r2"], norms=NORMALIZATIONS,
                  bcs=BIAS_CORRECTIONS, seeds=[1]),
        ],
        scaling=dict(scene="contact", methods=three, frames=8, warmup=2, vpls=None,
                     sizes=[(80, 45), (160, 90), (320, 180)], neighbor_rounds=36, repeats=3,
                     vpl_counts=[1000, 10000, 100000, 300000, None, 4000000], base=(160, 90), paired=20,
                     tiles=["hybrid"]),
        timing=dict(scene="contact", methods=three, rpps=[1.0, 1.5, 2.0], repeats=4, frames=24, warmup=8, vpls=None,
                    paired=40))
    # The whole cross product the issue names; hours on lavapipe (see --dry-run), minutes on a GPU.
    full = dict(
        width=160, height=90, frames=32, warmup=4, seeds=[1, 2, 3], trace=1024, vpls=None,
        groups=[
            group(SCENES, METHODS, VIS_ALL, norms=NORMALIZATIONS, bcs=BIAS_CORRECTIONS),
            group(SCENES, METHODS, VIS_ALL, norms=NORMALIZATIONS, bcs=BIAS_CORRECTIONS, width=320, height=180),
            group(SCENES, ["pdfsim", "hybrid"], VIS_ALL, variants=[v for v in VARIANTS if v != "default"]),
        ],
        scaling=dict(scene="contact", methods=METHODS, frames=8, warmup=2, vpls=None,
                     sizes=[(320, 180), (640, 360), (1280, 720)], neighbor_rounds=36, repeats=3,
                     vpl_counts=[1000, 10000, 100000, 300000, None, 4000000], base=(640, 360), paired=20,
                     tiles=["geometric", "pdfsim", "hybrid"]),
        timing=dict(scene="contact", methods=["geometric", "pdfsim", "hybrid"], rpps=RPPS, repeats=5, frames=64,
                    warmup=16, vpls=None, paired=60))
    return dict(tiny=tiny, quick=quick, study=study, full=full)


MODES = _modes()


def config_key(config):
    """Stable hash of a configuration (a run when it holds the seed): the file name of its record."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def _main_runs(spec, scenes, methods):
    out = []
    for g in spec["groups"]:
        o = g["over"]
        for scene, method, (vis, rpp), variant, norm, bc in itertools.product(
                g["scenes"], g["methods"], g["vis"], g["variants"], g["norms"], g["bcs"]):
            if variant not in VARIANTS or method not in VARIANTS[variant][1]:
                continue
            if bc == "ray_traced" and vis == "none":
                continue  # the correction traces the visibility that --no-visibility-reuse already has
            if scenes and scene not in scenes or methods and method not in methods:
                continue
            cfg = dict(part="main", scene=scene, method=method, variant=variant, visibility=vis, rpp=rpp,
                       normalization=norm, bias_correction=bc, neighbors=o.get("neighbors", 4),
                       vpls=o.get("vpls", spec["vpls"]), width=o.get("width", spec["width"]),
                       height=o.get("height", spec["height"]), frames=o.get("frames", spec["frames"]),
                       warmup=o.get("warmup", spec["warmup"]), trace=spec["trace"])
            for seed in o.get("seeds", spec["seeds"]):
                out.append(dict(cfg, seed=seed))
    return out


def _scaling_runs(spec, methods):
    """Image sizes and light counts as separate runs at k = 4, `repeats` times (seed = repeat; the
    repeat outermost, so that a slow spell of a shared machine falls on one repeat of every point,
    not on every repeat of one point; the rows pool the repeats' frames). The neighbours k = 0..8
    are timed inside the first repeat's base-size run (`neighbor_rounds` rounds, the sample's
    --neighbor-scaling-timing: every k in each round of one submission, so a change of the
    machine's speed falls on every k alike; a multiple of 18 rounds is a whole balanced design for
    the 9 values of k). The image sizes' runs also time their spatial pass against the geometric
    heuristic's in one submission (`paired` pairs, --paired-spatial-timing): separate runs of one
    method share a minute of the machine, but two methods' runs do not, so a method's cost per pixel
    is read against geometric's at each size from the pairs, not from the two runs' levels.
    The light counts go past the CPU caches (24 bytes of light data per VPL: the VPL and its alias
    bin, scene_layout.h; 300k = 7 MB, 4M = 96 MB), so the series shows where the growth stops.
    The methods in `tiles` run the light-count series a second time with presampled light tiles
    (variant "tiles": 128 x 1024 entries of 20 bytes, 2.6 MB, whatever the light count)."""
    s = spec["scaling"]
    base_w, base_h = s["base"]
    points = [(w, h, s["vpls"]) for w, h in s["sizes"]]
    if (base_w, base_h) not in s["sizes"]:
        points.append((base_w, base_h, s["vpls"]))
    # A light count of None is the scene's own (contact: 1M VPLs, scenes/contact.json), i.e. the
    # base point itself, not a second run of it.
    points += [(base_w, base_h, v) for v in s["vpl_counts"]]
    points = list(dict.fromkeys(points))
    out = []
    for rep in range(1, s.get("repeats", 1) + 1):
        for method in s["methods"]:
            if methods and method not in methods:
                continue
            for w, h, v in points:
                run = dict(part="scaling", scene=s["scene"], method=method, variant="default", visibility="reuse",
                           rpp=1.0, normalization="inv_m", bias_correction="off", neighbors=4, vpls=v, width=w,
                           height=h, frames=s["frames"], warmup=s["warmup"], trace=0, seed=rep)
                if rep == 1 and (w, h, v) == (base_w, base_h, s["vpls"]):
                    run["neighbor_scaling"] = s["neighbor_rounds"]
                if s.get("paired") and (w, h) in s["sizes"] and v == s["vpls"]:
                    run["paired"] = s["paired"]
                out.append(run)
                # The light-count series again with presampled light tiles, each point right after
                # its run without them (the same minute of the machine).
                if method in s.get("tiles", []) and (w, h) == (base_w, base_h) and (v in s["vpl_counts"] or v == s["vpls"]):
                    out.append(dict(run, variant="tiles"))
                    out[-1].pop("neighbor_scaling", None)
                    out[-1].pop("paired", None)
    return out


def _timing_runs(spec, methods):
    t = spec["timing"]
    out = []
    for rep_seed, rpp, method in itertools.product(range(1, t["repeats"] + 1), t["rpps"], t["methods"]):
        if methods and method not in methods:
            continue
        out.append(dict(part="timing", scene=t["scene"], method=method, variant="default", visibility="reuse", rpp=rpp,
                        normalization="inv_m", bias_correction="off", neighbors=4, vpls=t["vpls"], width=spec["width"],
                        height=spec["height"], frames=t["frames"], warmup=t["warmup"], trace=0, seed=rep_seed,
                        paired=t["paired"]))
    return out


def plan(mode, scenes=None, methods=None, scaling=True):
    """The runs of a mode, deduplicated by key, in a stable order (main, timing, scaling)."""
    spec = MODES[mode]
    runs = _main_runs(spec, scenes, methods)
    if scaling:
        runs += _timing_runs(spec, methods) + _scaling_runs(spec, methods)
    seen, out = set(), []
    for r in runs:
        k = config_key(r)
        if k not in seen:
            seen.add(k)
            out.append(r)
    return out


def config_of(run):
    """The configuration of a run: the run without its seed."""
    return {k: v for k, v in run.items() if k != "seed"}


def sample_args(run, reference_cache):
    """The sample's command line for a run (without --out)."""
    a = ["--scene", run["scene"], "--method", run["method"], "--normalization", run["normalization"],
         "--bias-correction", run["bias_correction"], "--rpp", "%g" % run["rpp"],
         "--neighbors", str(run["neighbors"]), "--width", str(run["width"]), "--height", str(run["height"]),
         "--frames", str(run["frames"]), "--warmup", str(run["warmup"]), "--seed", str(run["seed"])]
    if run["visibility"] == "adaptive":
        a.append("--adaptive")
    elif run["visibility"] == "none":
        a.append("--no-visibility-reuse")
    if run["vpls"] is not None:
        a += ["--vpls", str(run["vpls"])]
    if run["trace"]:
        a += ["--trace-reference", str(run["trace"]), "--reference-cache", reference_cache]
    if run.get("paired"):
        a += ["--paired-spatial-timing", str(run["paired"])]
    if run.get("neighbor_scaling"):
        a += ["--neighbor-scaling-timing", str(run["neighbor_scaling"])]
    return a + VARIANTS[run["variant"]][0]


def describe(run):
    vis = "rpp %g" % run["rpp"] if run["visibility"] == "reuse" else run["visibility"]
    extra = "" if run["variant"] == "default" else " [%s]" % run["variant"]
    if run["normalization"] != "inv_m" or run["bias_correction"] != "off":
        extra += " %s/%s" % (run["normalization"], run["bias_correction"])
    if run["part"] != "main":
        extra += " k=%d vpls=%s" % (run["neighbors"], run["vpls"] or "scene")
        if run.get("neighbor_scaling"):
            extra += " +k=0..8 x%d" % run["neighbor_scaling"]
    return "%s%s %s %s%s %dx%d seed %d" % ("" if run["part"] == "main" else run["part"] + ": ", run["scene"], run["method"],
                                         vis, extra, run["width"], run["height"], run["seed"])
