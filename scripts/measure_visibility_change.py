#!/usr/bin/python3
"""Measures a temporal option of the sample on the scenes of tests/stability_sample, geometric as the
baseline, with the numbers those tests compute (tests/stability_sample/test_moving.cpp,
test_disocclusion.cpp). By default PdfsimParams.visibility_change_factor: the fix on (factor 0)
against off (factor 1, the talk's behaviour); `--option history-rise-ratio --values 2,0
--sweep-geometric` measures the history rise (which the geometric method uses too):

  - moving occluder (occluder_slide.json, 28 frames): SMAPE over the pixels whose reference changed,
    pixel-weighted over frames 16..27 (masked_mean of smape_changed), and split by the sign of the
    pixel's latest change (smape_brightened: an occluder uncovered it; smape_darkened: covered);
  - moving light (moving_light.json, 30 frames): mean SMAPE over frames 16..29, lambda 1000 and 0;
  - glossy pan (glossy_pan.json, 44 frames): glossy-pixel SMAPE during the pan (32..43) and the lag
    (pan minus frames 20..27);
  - cold start and disocclusion (disocclusion.json, 57 frames): the first frame whose SMAPE (mean over
    the seeds) is within 10 % of the steady one (frames 24..31), and the revealed pixels' SMAPE at
    ages 1, 2, 5, 15 from the age histogram (the same difference test_disocclusion.cpp takes).

Usage: scripts/measure_visibility_change.py SAMPLE_EXE OUT_DIR [--option NAME] [--values 1,0]
       [--sweep-geometric] [--seeds 1,2] [--skip light,glossy,disocclusion]
(VK_DRIVER_FILES is set to lavapipe unless already set). Writes OUT_DIR/summary.json and prints a table.
"""
import argparse
import json
import os

from traced_runs import STABILITY_SCENES, frame_mean, masked_mean
from traced_runs import run as traced_run


def run(exe, out, scene, args, frames, seed, cache):
    return traced_run(exe, out, os.path.join(STABILITY_SCENES, scene), args, frames, seed, cache=cache)


def mean(v):
    return sum(v) / len(v)


def se(v):
    if len(v) < 2:
        return 0.0
    m = mean(v)
    return (sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)) ** 0.5


def fmt(v):
    return "%.4f +- %.4f" % (mean(v), se(v))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("out")
    ap.add_argument("--option", default="visibility-change-factor", help="the sample option swept (without --)")
    ap.add_argument("--values", "--factors", dest="values", default="1,0")
    ap.add_argument("--sweep-geometric", action="store_true", help="sweep the option for the geometric runs too")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--skip", default="", help="comma-separated: light, glossy, disocclusion")
    a = ap.parse_args()
    skip = set(x for x in a.skip.split(",") if x)
    os.environ.setdefault("VK_DRIVER_FILES", "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
    factors = a.values.split(",")
    opt = "--" + a.option
    seeds = [int(s) for s in a.seeds.split(",")]
    cache = os.path.join(a.out, "reference_cache")
    os.makedirs(cache, exist_ok=True)
    # The defaults (lobe count, N0 = 4, history cap 4), the talk's version and the previous defaults
    # (N0 = 20, RTXDI's history cap of 20; compared with geometric at that cap too).
    h20 = ["--n0", "20", "--history-cap", "20"]
    modes = [("hybrid lobe N0=4 h4 (default)", ["--method", "hybrid"]),
             ("hybrid M N0=20 h20 (talk)", ["--method", "hybrid", "--hybrid-count", "reservoir"] + h20),
             ("hybrid lobe N0=20 h20 (before)", ["--method", "hybrid"] + h20),
             ("pdfsim (similarity alone)", ["--method", "pdfsim"])]
    geo = ("geometric", ["--method", "geometric"])
    geo20 = ("geometric h20", ["--method", "geometric", "--history-cap", "20"])
    summary = {}

    def swept(name, args):
        for fa in factors:
            yield "%s %s=%s" % (name, a.option, fa), args + [opt, fa]

    def variants(with_similarity=True):
        for name, args in (geo, geo20):
            if a.sweep_geometric:
                yield from swept(name, args)
            else:
                yield name, args
        for name, args in modes:
            if not with_similarity and args == ["--method", "pdfsim"]:
                continue
            yield from swept(name, args)

    print("== moving occluder: smape_changed, frames 16..27 (mean +- s.e. over seeds %s); minus geometric" % seeds)
    occ = {}
    split = {}
    rays = {}
    for name, args in variants():
        runs = [run(a.exe, a.out, "occluder_slide.json", args, 28, s, cache) for s in seeds]
        occ[name] = [masked_mean(r, "smape_changed", "changed_pixels", 16, 27) for r in runs]
        split[name] = {k: [masked_mean(r, "smape_" + k, k + "_pixels", 16, 27) for r in runs]
                       for k in ("brightened", "darkened")}
        rays[name] = [r["rpp_traced"] for r in runs]

    def base(name):  # the geometric run with the same history cap (and, swept, the same value)
        g = "geometric h20" if "h20" in name else "geometric"
        if a.sweep_geometric:
            g += name[name.rindex(" " + a.option + "="):]
        return g

    for name, v in occ.items():
        d = [x - g for x, g in zip(v, occ[base(name)])]
        print("  %-44s %s   minus %s %s%s   rays per pixel %.3f" % (name, fmt(v), base(name), fmt(d),
                                                                  "" if mean(d) <= 2 * se(d) else "  (worse)", mean(rays[name])))
        print("  %-44s   brightened %s, darkened %s" % ("", fmt(split[name]["brightened"]), fmt(split[name]["darkened"])))
    summary["occluder_smape_changed"] = occ
    summary["occluder_smape_split"] = split
    summary["occluder_rays_per_pixel"] = rays

    print("== moving light: mean smape frames 16..29; gain = lambda 0 minus lambda 1000 (paired by seed)")
    ml = {}
    for name, args in ([] if "light" in skip else variants(False)):
        w = [frame_mean(run(a.exe, a.out, "moving_light.json", args, 30, s, cache), "smape", 16, 29) for s in seeds]
        wo = [frame_mean(run(a.exe, a.out, "moving_light.json", args + ["--moving-light-lambda", "0"], 30, s, cache), "smape", 16, 29)
              for s in seeds]
        gain = [y - x for x, y in zip(w, wo)]
        ml[name] = {"lambda1000": w, "lambda0": wo}
        print("  %-44s lambda 1000 %s, lambda 0 %s, gain %s" % (name, fmt(w), fmt(wo), fmt(gain)))
    summary["moving_light_smape"] = ml

    print("== glossy pan: glossy smape during the pan (32..43), lag (pan - 20..27)")
    gp = {}
    for name, args in ([] if "glossy" in skip else variants(False)):
        pan, lag, gr = [], [], []
        for s in seeds:
            r = run(a.exe, a.out, "glossy_pan.json", args, 44, s, cache)
            gr.append(r["rpp_traced"])
            still = masked_mean(r, "smape_glossy", "glossy_pixels", 20, 27)
            moving = masked_mean(r, "smape_glossy", "glossy_pixels", 32, 43)
            pan.append(moving)
            lag.append(moving - still)
        gp[name] = {"pan": pan, "lag": lag, "rays_per_pixel": gr}
        print("  %-44s pan %s, lag %s, rays per pixel %.3f" % (name, fmt(pan), fmt(lag), mean(gr)))
    summary["glossy_pan"] = gp

    print("== disocclusion: cold start (first frame within 10 % of steady 24..31), revealed smape at ages 1, 2, 5, 15")
    dis = {}
    for name, args in ([] if "disocclusion" in skip else variants(False)):
        curves, revealed = [], []
        for s in seeds:
            r = run(a.exe, a.out, "disocclusion.json", args, 57, s, cache)
            fr = r["trace"]["frames"]
            curves.append([fr[f]["smape"] for f in range(32)])
            rev = []
            for age in range(1, 16):
                y = r["trace"]["age"][age - 1]
                x = fr[age - 1]
                n = y["pixels"] - x["surface_pixels"]
                rev.append((y["smape"] * y["pixels"] - x["smape"] * x["surface_pixels"]) / n)
            revealed.append(rev)
        curve = [mean([c[f] for c in curves]) for f in range(32)]
        steady = mean(curve[24:32])
        rec = next((f for f in range(32) if curve[f] <= 1.1 * steady), 32)
        ages = {age: [rv[age - 1] for rv in revealed] for age in (1, 2, 5, 15)}
        dis[name] = {"cold_recover_frame": rec, "steady": steady, "revealed": ages}
        print("  %-44s cold start within 10 %% from frame %2d (steady %.4f); revealed %s" %
              (name, rec, steady, ", ".join("age %d %s" % (k, fmt(v)) for k, v in ages.items())))
    for name, v in dis.items():
        if not name.startswith("geometric"):
            g = dis[base(name)]["revealed"]
            worst = max(mean([x - y for x, y in zip(v["revealed"][k], g[k])]) for k in g)
            print("  %-44s revealed minus %s, worst of ages 1, 2, 5, 15: %+.4f" % (name, base(name), worst))
    summary["disocclusion"] = dis
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
