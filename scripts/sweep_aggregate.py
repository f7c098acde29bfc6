#!/usr/bin/python3
"""sweep_aggregate.py - from the sample's run records (record.json with the error trace, see the
run-record contract of issue 7) to one CSV row per configuration (all seeds of it pooled), the
per-frame series behind chart 3 and the scaling CSV.

Rules (docs/results.md repeats them):
- a run's errors are means over its frames f >= warmup (all frames when frames <= warmup);
  the mask-restricted ones (contact, glossy, young, changed) over the frames whose mask is not
  empty, flicker over the frames where it is defined (>= 0); recover_frames as the contract:
  the first frame whose SMAPE is within 10 % of the mean SMAPE of the last max(1, frames/4) frames;
- a configuration's errors are the means of its runs' (one run per seed); smape_sd and bias_sd are
  their standard deviations over seeds (n - 1; empty with one seed);
- milliseconds: the per-frame values after warm-up of every seed pooled; ms_* is their median,
  ms_frame_p25/p75 their quartiles, ms_*_min their minimum (on a loaded CPU device the minimum is
  the better estimate of the unloaded time); ms_frame_seed_sd the spread of the seeds' medians;
- an empty CSV cell means "not measured" (an empty mask in every run, one seed for an sd).
"""
import csv
import math
import os
import statistics

import sweep_plan

REQUIRED = ["scene", "method", "visibility", "rpp", "width", "height", "frames", "seeds", "device",
            "ms_frame", "ms_initial", "ms_temporal", "ms_spatial", "ms_shade", "smape", "relmse", "bias",
            "bias_contact", "flicker", "recover_frames"]
EXTRA = ["variant", "normalization", "bias_correction", "neighbors", "vpls", "warmup", "reference_samples",
         "ms_frame_p25", "ms_frame_p75", "ms_frame_seed_sd", "ms_frame_min", "ms_spatial_min", "ms_gbuffer", "ms_presample", "smape_sd", "bias_sd", "smape_contact",
         "smape_glossy", "bias_glossy", "smape_young", "smape_changed", "bias_changed", "smape_lit", "rpp_traced",
         "load1", "others_cores", "seconds", "config"]
COLUMNS = REQUIRED + EXTRA
# The timing part's paired spatial-pass timing (the sample's record "paired_spatial"), pooled over
# the repeats: spatial_ratio_paired = geometric mean of the per-pair ratios method / geometric, with
# a normal-approximation 95 % interval (_lo, _hi) over all pairs; its _repeat_sd = the spread of the
# repeats' own ratios (a repeat is a separate process); frame_ratio_paired = F / (F - d) with F the
# row's ms_frame and d the mean paired difference in ms (the frame with geometric's spatial pass).
PAIRED_COLUMNS = ["paired_pairs", "spatial_ratio_paired", "spatial_ratio_paired_lo", "spatial_ratio_paired_hi",
                  "spatial_ratio_paired_repeat_sd", "frame_ratio_paired"]
SCALING_COLUMNS = ["part", "scene", "method", "variant", "rpp", "width", "height", "pixels", "neighbors", "vpls", "frames", "seeds",
                   "device", "ms_frame", "ms_frame_p25", "ms_frame_p75", "ms_frame_seed_sd", "ms_frame_min"] + \
                  ["ms_" + p for p in sweep_plan.PASSES] + ["ms_%s_min" % p for p in sweep_plan.PASSES] + \
                  PAIRED_COLUMNS + ["rpp_traced", "load1", "others_cores", "config"]
# The neighbours series: one row per k of each scaling run that timed k = 0..8 interleaved (the
# sample's record "neighbor_scaling", integration_samples/vulkan_gbuffer/neighbor_scaling.hpp):
# ms_spatial_profile = the within-round profile at the median round's level, ms_spatial_median =
# the raw median over rounds; the run's line through the profile (intercept_ms + per_neighbor_ms k,
# r2, max_residual_fraction) and one neighbour's cost against the pass without neighbours
# (per_neighbor_fraction with its 95 % interval over the rounds, _lo, _hi), repeated on each k's row.
NEIGHBOR_COLUMNS = ["scene", "method", "width", "height", "pixels", "vpls", "seed", "device", "rounds", "neighbors",
                    "ms_spatial_profile", "ms_spatial_median", "intercept_ms", "per_neighbor_ms", "r2",
                    "max_residual_ms", "max_residual_fraction", "per_neighbor_fraction", "per_neighbor_fraction_lo",
                    "per_neighbor_fraction_hi", "load1", "config"]

# Mask-restricted fields and the pixel count that says whether the mask was empty that frame.
MASKED = {"smape_contact": "contact_pixels", "bias_contact": "contact_pixels", "smape_glossy": "glossy_pixels",
          "bias_glossy": "glossy_pixels", "smape_young": "young_pixels", "smape_changed": "changed_pixels",
          "bias_changed": "changed_pixels", "smape_lit": "lit_pixels"}
PLAIN = ["smape", "relmse", "bias"]
SERIES = ["smape", "relmse", "bias", "smape_contact", "bias_contact", "smape_changed", "bias_changed", "smape_young",
          "flicker"]


class RecordError(ValueError):
    pass


def _mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def _frame_value(fr, name):
    """A per-frame field, None where it is not defined (empty mask, flicker at frame 0)."""
    v = fr.get(name)
    if v is None:
        return None
    if name in MASKED and fr.get(MASKED[name], 0) <= 0:
        return None
    if name == "flicker" and v < 0:
        return None
    if not math.isfinite(v):
        raise RecordError("frame %s: %s is not finite (%r)" % (fr.get("frame"), name, v))
    return float(v)


def recover_frames(smapes):
    """First frame f with smape_f <= 1.1 * steady; steady = mean of the last max(1, n/4) frames."""
    if not smapes:
        return None
    tail = max(1, len(smapes) // 4)
    steady = sum(smapes[-tail:]) / tail
    for f, s in enumerate(smapes):
        if s <= 1.1 * steady:
            return f
    return -1


def run_summary(rec):
    """A run's trace reduced to one value per field (None = not defined)."""
    trace = rec.get("trace")
    if not trace or not trace.get("frames"):
        raise RecordError("record has no error trace (was the sample run with --trace-reference?)")
    frames = sorted(trace["frames"], key=lambda fr: fr["frame"])
    warmup = int(rec.get("warmup", 0))
    kept = [fr for fr in frames if fr["frame"] >= warmup] or frames
    out = {}
    for name in PLAIN + list(MASKED) + ["flicker"]:
        out[name] = _mean(_frame_value(fr, name) for fr in kept)
        if name in PLAIN and out[name] is None:
            raise RecordError("trace frames lack %s" % name)
    out["recover_frames"] = recover_frames([float(fr["smape"]) for fr in frames])
    out["reference_samples"] = trace.get("reference_samples")
    return out


def _pooled_ms(records, pass_name=None):
    vals, medians = [], []
    for rec in records:
        if pass_name is None:
            xs = rec.get("frame_ms") or [rec.get("frame_ms_median")]
        else:
            xs = (rec.get("pass_ms") or {}).get(pass_name) or [(rec.get("pass_ms_median") or {}).get(pass_name)]
        xs = [float(x) for x in xs if x is not None and x >= 0]
        vals += xs
        if xs:
            medians.append(statistics.median(xs))
    return vals, medians


def _quantile(xs, q):
    xs = sorted(xs)
    if not xs:
        return None
    pos = q * (len(xs) - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def _sd(xs):
    xs = [x for x in xs if x is not None]
    return statistics.stdev(xs) if len(xs) > 1 else None


def neighbor_rows(runs_and_records):
    """The rows of NEIGHBOR_COLUMNS: each record with a neighbor_scaling, one row per k (the record's
    own statistics; nothing is recomputed here)."""
    rows = []
    for run, rec in runs_and_records:
        ns = rec.get("neighbor_scaling")
        if not ns:
            continue
        ks, prof, med = ns.get("neighbors") or [], ns.get("ms_profile") or [], ns.get("ms_median") or []
        ci = ns.get("per_neighbor_fraction_ci95") or [None, None]
        for i, k in enumerate(ks):
            rows.append(dict(scene=run["scene"], method=run["method"], width=run["width"], height=run["height"],
                             pixels=run["width"] * run["height"], vpls=rec.get("vpls", run["vpls"]), seed=run["seed"],
                             device=str(rec.get("device", "?")), rounds=ns.get("rounds"), neighbors=k,
                             ms_spatial_profile=prof[i] if i < len(prof) else None,
                             ms_spatial_median=med[i] if i < len(med) else None,
                             intercept_ms=ns.get("intercept_ms"), per_neighbor_ms=ns.get("per_neighbor_ms"),
                             r2=ns.get("r2"), max_residual_ms=ns.get("max_residual_ms"),
                             max_residual_fraction=ns.get("max_residual_fraction"),
                             per_neighbor_fraction=ns.get("per_neighbor_fraction"), per_neighbor_fraction_lo=ci[0],
                             per_neighbor_fraction_hi=ci[1], load1=(rec.get("sweep") or {}).get("loadavg", [None])[0],
                             config=sweep_plan.config_key(sweep_plan.config_of(run))))
    return rows


def _paired_fields(records, ms_frame):
    logs, diffs, per_repeat = [], [], []
    for rec in records:
        p = rec.get("paired_spatial") or {}
        a, b = p.get("ms") or [], p.get("baseline_ms") or []
        mine = [math.log(x / y) for x, y in zip(a, b) if x and y and x > 0 and y > 0]
        diffs += [x - y for x, y in zip(a, b) if x is not None and y is not None]
        logs += mine
        if mine:
            per_repeat.append(math.exp(sum(mine) / len(mine)))
    row = {k: None for k in PAIRED_COLUMNS}
    if len(logs) < 2:
        return row
    m = sum(logs) / len(logs)
    se = statistics.stdev(logs) / math.sqrt(len(logs))
    d = sum(diffs) / len(diffs)
    row.update(paired_pairs=len(logs), spatial_ratio_paired=math.exp(m), spatial_ratio_paired_lo=math.exp(m - 1.96 * se),
               spatial_ratio_paired_hi=math.exp(m + 1.96 * se), spatial_ratio_paired_repeat_sd=_sd(per_repeat),
               frame_ratio_paired=ms_frame / (ms_frame - d) if ms_frame and ms_frame - d > 0 else None)
    return row


def _timing_fields(records):
    row = {}
    frame, seed_medians = _pooled_ms(records)
    row["ms_frame"] = _quantile(frame, 0.5)
    row["ms_frame_p25"] = _quantile(frame, 0.25)
    row["ms_frame_p75"] = _quantile(frame, 0.75)
    row["ms_frame_seed_sd"] = _sd(seed_medians)
    row["ms_frame_min"] = min(frame) if frame else None
    for p in sweep_plan.PASSES:
        vals = _pooled_ms(records, p)[0]
        row["ms_" + p] = _quantile(vals, 0.5)
        row["ms_%s_min" % p] = min(vals) if vals else None
    row.update(_paired_fields(records, row["ms_frame"]))
    row["rpp_traced"] = _mean(float(r.get("rpp_traced", 0.0)) for r in records)
    row["device"] = ";".join(sorted({str(r.get("device", "?")) for r in records}))
    row["load1"] = _mean((r.get("sweep") or {}).get("loadavg", [None])[0] for r in records)
    row["others_cores"] = _mean((r.get("sweep") or {}).get("others_cores") for r in records)
    row["seconds"] = _mean(r.get("seconds") for r in records)
    return row


def _group(runs_and_records):
    groups = {}
    for run, rec in runs_and_records:
        cfg = sweep_plan.config_of(run)
        groups.setdefault(sweep_plan.config_key(cfg), (cfg, []))[1].append((run["seed"], rec))
    for key, (cfg, items) in groups.items():
        items.sort(key=lambda it: it[0])
        yield key, cfg, [rec for _, rec in items]


def config_rows(runs_and_records):
    """One row per configuration of the main part: {column: value or None}."""
    rows = []
    for key, cfg, records in _group(runs_and_records):
        sums = [run_summary(r) for r in records]
        row = {k: cfg[k] for k in ["scene", "method", "variant", "visibility", "rpp", "normalization",
                                   "bias_correction", "neighbors", "width", "height", "frames", "warmup"]}
        row["vpls"] = records[0].get("vpls", cfg["vpls"])
        row["seeds"] = len(records)
        row["config"] = key
        row.update(_timing_fields(records))
        for name in PLAIN + list(MASKED) + ["flicker", "recover_frames"]:
            row[name] = _mean(s[name] for s in sums)
        # smape_lit is missing from records older than the field: a row pools it over every seed
        # or leaves it empty, never over fewer seeds than its smape.
        if any(s["smape_lit"] is None for s in sums):
            row["smape_lit"] = None
        row["smape_sd"] = _sd([s["smape"] for s in sums])
        row["bias_sd"] = _sd([s["bias"] for s in sums])
        row["reference_samples"] = sums[0]["reference_samples"]
        rows.append(row)
    return rows


def series(runs_and_records):
    """Per configuration: per-frame means over seeds of SERIES and the pixel-weighted error by age."""
    out = {}
    for key, cfg, records in _group(runs_and_records):
        n = max(len(r["trace"]["frames"]) for r in records)
        per = {name: [] for name in SERIES}
        for f in range(n):
            frs = [fr for r in records for fr in r["trace"]["frames"] if fr["frame"] == f]
            for name in SERIES:
                per[name].append(_mean(_frame_value(fr, name) for fr in frs))
        ages = {}
        for r in records:
            for a in r["trace"].get("age", []):
                s = ages.setdefault(int(a["age"]), [0.0, 0.0, 0.0])
                px = float(a.get("pixels", 0))
                if px > 0:
                    s[0] += px * float(a["smape"])
                    s[1] += px * float(a["bias"])
                    s[2] += px
        age = [{"age": a, "smape": s[0] / s[2], "bias": s[1] / s[2], "pixels": s[2]}
               for a, s in sorted(ages.items()) if s[2] > 0]
        out[key] = {"config": cfg, "seeds": len(records), "frames": per, "age": age}
    return out


def scaling_rows(runs_and_records):
    """One row per measured point: runs whose configurations differ only in naming the scene's own
    light count (vpls None) or not, or in timing the neighbours series after their frames
    (neighbor_scaling), are the same point and are pooled."""
    merged = {}
    for run, rec in runs_and_records:
        cfg = dict(sweep_plan.config_of(run), vpls=rec.get("vpls", run["vpls"]))
        cfg.pop("neighbor_scaling", None)
        merged.setdefault(sweep_plan.config_key(cfg), []).append((dict(cfg, seed=run["seed"]), rec))
    rows = []
    for pairs in merged.values():
        rows += _scaling_rows(pairs)
    return rows


def _scaling_rows(runs_and_records):
    rows = []
    for key, cfg, records in _group(runs_and_records):
        row = {k: cfg[k] for k in ["part", "scene", "method", "variant", "rpp", "width", "height", "neighbors", "frames"]}
        row["pixels"] = cfg["width"] * cfg["height"]
        row["vpls"] = records[0].get("vpls", cfg["vpls"])
        row["seeds"] = len(records)
        row["config"] = key
        row.update(_timing_fields(records))
        rows.append(row)
    return rows


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return str(int(v))
    if isinstance(v, float):
        return "%.6g" % v
    return str(v)


def write_csv(path, rows, columns):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c)) for c in columns])
    os.replace(tmp, path)


STRING_COLUMNS = {"part", "scene", "method", "variant", "visibility", "normalization", "bias_correction", "device",
                  "config"}


def _number(v):
    try:
        return int(v)
    except ValueError:
        return float(v)


def read_csv(path):
    """Rows with numbers converted back (empty cell -> None)."""
    with open(path, newline="") as f:
        return [{k: (None if v == "" else v if k in STRING_COLUMNS else _number(v)) for k, v in r.items()}
                for r in csv.DictReader(f)]
