#!/usr/bin/python3
"""tests/sweep/check_sweep.py - scripts/sweep.py --mode tiny with the real sample, then checks:
- the CSV has every column issue 7 names, one row per planned configuration (no more, no less),
  finite numbers in every required column, SMAPE in [0, 2], positive milliseconds;
- each run's SMAPE, relMSE and bias as the sweep recomputes them from the per-frame trace equal the
  sample's own trace summary (the two readings of the contract agree);
- the timing and scaling CSVs have one row per configuration of their part, the neighbours CSV
  k = 0..8 for each method's interleaved run; every chart exists as
  PNG and SVG;
- resume: a second call runs 0 runs and writes the same CSV byte for byte; with one record
  removed, a third call runs exactly 1;
- bad command lines exit 2 naming the option.
usage: check_sweep.py --sample PATH --out DIR
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
SWEEP = os.path.join(SCRIPTS, "sweep.py")
sys.path.insert(0, SCRIPTS)
import sweep_plan  # noqa: E402

# Issue 7's list, written out here rather than imported: the test must not agree with a typo.
REQUIRED = ["scene", "method", "visibility", "rpp", "width", "height", "frames", "seeds", "device", "ms_frame",
            "ms_initial", "ms_temporal", "ms_spatial", "ms_shade", "smape", "relmse", "bias", "bias_contact",
            "flicker", "recover_frames"]
TEXT = {"scene", "method", "visibility", "device"}
CHARTS = ["ms_vs_smape", "smape_vs_rpp", "temporal", "pictures", "scaling"]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def sweep(args, *extra):
    cmd = [sys.executable, SWEEP, "--mode", "tiny", "--sample", args.sample, "--out", args.out] + list(extra)
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout[-4000:])
    return p.returncode, p.stdout, time.time() - t0


def to_rows(path):
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        return r.fieldnames, list(r)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sample", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)

    rc, out, wall = sweep(args)
    check(rc == 0, "first sweep exits 0 (got %d)" % rc)
    print("tiny sweep: %.1f s (design goal < 90 s on 2 quiet cores)" % wall)
    runs = sweep_plan.plan("tiny")
    main_keys = {sweep_plan.config_key(sweep_plan.config_of(r)) for r in runs if r["part"] == "main"}
    # A scaling row pools the runs that differ only in timing the neighbours after their frames.
    part_keys = {part: {sweep_plan.config_key({k: v for k, v in sweep_plan.config_of(r).items() if k != "neighbor_scaling"})
                        for r in runs if r["part"] == part} for part in ("scaling", "timing")}

    csv_path = os.path.join(args.out, "sweep_tiny.csv")
    header, rows = to_rows(csv_path)
    for c in REQUIRED:
        check(c in header, "CSV column %s" % c)
    check(len(rows) == len(main_keys), "one row per configuration: %d rows, %d configurations" % (len(rows), len(main_keys)))
    check({r.get("config") for r in rows} == main_keys, "the rows are the planned configurations")
    for r in rows:
        for c in REQUIRED:
            v = r.get(c, "")
            if c in TEXT:
                check(v != "", "row %s: %s is empty" % (r.get("config"), c))
                continue
            try:
                x = float(v)
            except ValueError:
                check(False, "row %s: %s = %r is not a number" % (r.get("config"), c, v))
                continue
            check(math.isfinite(x), "row %s: %s = %r is finite" % (r.get("config"), c, v))
        check(0.0 <= float(r["smape"]) <= 2.0, "row %s: smape in [0, 2]" % r["config"])
        check(float(r["ms_frame"]) > 0.0, "row %s: ms_frame > 0" % r["config"])
        check(r["seeds"] == "1", "row %s: seeds = 1" % r["config"])

    for run in runs:
        if run["part"] != "main":
            continue
        with open(os.path.join(args.out, "runs", sweep_plan.config_key(run) + ".json")) as f:
            rec = json.load(f)
        import sweep_aggregate
        mine = sweep_aggregate.run_summary(rec)
        theirs = rec["trace"]["summary"]
        for k in ("smape", "relmse", "bias", "recover_frames"):
            check(abs(mine[k] - theirs[k]) <= 1e-9 * max(1.0, abs(theirs[k])),
                  "%s: %s recomputed %r, sample's summary %r" % (sweep_plan.describe(run), k, mine[k], theirs[k]))
        check(rec["sweep"]["run"] == run, "the record names its run")

    for part, keys in part_keys.items():
        _, srows = to_rows(os.path.join(args.out, "%s_tiny.csv" % part))
        check(keys and {r["config"] for r in srows} == keys, "%s CSV: one row per %s configuration" % (part, part))
        for r in srows:
            check(math.isfinite(float(r["ms_frame"])) and float(r["ms_frame"]) > 0, "%s row %s: ms_frame" % (part, r["config"]))
            if part == "timing":  # the paired spatial-pass timing, pooled over the repeats
                ok = r.get("spatial_ratio_paired") not in (None, "")
                ok = ok and float(r["spatial_ratio_paired_lo"]) <= float(r["spatial_ratio_paired"]) <= float(r["spatial_ratio_paired_hi"])
                ok = ok and int(float(r["paired_pairs"])) == 2 * sweep_plan.MODES["tiny"]["timing"]["paired"]
                check(ok, "timing row %s: paired spatial ratio inside its interval, pairs of both repeats" % r["config"])
    # The neighbours series: 9 rows (k = 0..8) per scaling method, from its one interleaved run.
    _, nrows = to_rows(os.path.join(args.out, "neighbors_tiny.csv"))
    nruns = [r for r in runs if r["part"] == "scaling" and r.get("neighbor_scaling")]
    check(len(nruns) == len(sweep_plan.MODES["tiny"]["scaling"]["methods"]), "one interleaved neighbours run per method")
    check(sorted((r["method"], int(r["neighbors"])) for r in nrows) ==
          sorted((r["method"], k) for r in nruns for k in range(0, 9)), "neighbours CSV: k = 0..8 per method")
    for r in nrows:
        ok = float(r["ms_spatial_profile"]) > 0 and math.isfinite(float(r["per_neighbor_ms"]))
        check(ok and int(r["rounds"]) == sweep_plan.MODES["tiny"]["scaling"]["neighbor_rounds"],
              "neighbours row %s k=%s: positive profile, a line, the planned rounds" % (r["method"], r["neighbors"]))
    for name in CHARTS:
        for ext, magic in (("png", b"\x89PNG"), ("svg", b"<?xml")):
            p = os.path.join(args.out, "charts", "tiny_%s.%s" % (name, ext))
            ok = os.path.exists(p) and os.path.getsize(p) > 1000
            if ok:
                with open(p, "rb") as f:
                    ok = f.read(5).startswith(magic)
            check(ok, "chart %s" % p)
    check(os.path.exists(os.path.join(args.out, "targets_tiny.md")), "targets_tiny.md")

    with open(csv_path, "rb") as f:
        first_csv = f.read()
    rc, out, _ = sweep(args)
    check(rc == 0 and re.search(r"\b0 to run\b", out) and re.search(r"\b0 new runs\b", out),
          "second sweep: 0 runs to run (exit %d)" % rc)
    with open(csv_path, "rb") as f:
        check(f.read() == first_csv, "second sweep: the same CSV byte for byte")
    victim = sweep_plan.config_key(runs[0])
    os.remove(os.path.join(args.out, "runs", victim + ".json"))
    rc, out, _ = sweep(args)
    check(rc == 0 and re.search(r"\b1 to run\b", out), "third sweep after removing one record: 1 run (exit %d)" % rc)

    for extra, name in ((["--jobs", "0"], "--jobs"), (["--scenes", "nosuch"], "--scenes"),
                        (["--methods", "geometric,x"], "--methods")):
        rc, out, _ = sweep(args, *extra)
        check(rc == 2 and name in out, "%s exits 2 naming %s (got %d)" % (" ".join(extra), name, rc))
    p = subprocess.run([sys.executable, SWEEP, "--mode", "tiny", "--sample", os.path.join(args.out, "missing"),
                        "--out", args.out], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    check(p.returncode == 2 and "--sample" in p.stdout, "a missing --sample exits 2 naming it")

    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
