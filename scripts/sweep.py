#!/usr/bin/python3
"""sweep.py - issue 7's speed-against-accuracy study of the Vulkan sample, in one command.

Runs pdfsim_vulkan_gbuffer over scenes x methods x variants x visibility modes x normalization and
bias-correction modes x sizes x seeds (the mode picks the set: scripts/sweep_plan.py), each run with
--trace-reference against a reference cache shared by every run, keeps each run's record as
OUT/runs/<key>.json (key = hash of the run's arguments; an existing record is not run again, so an
interrupted sweep resumes; a rebuilt sample does not invalidate them: remove the records to rerun;
each record names the binary by its SHA-1 in "sweep"), then writes
  OUT/sweep_<mode>.csv     one row per configuration, seeds pooled (columns: sweep_aggregate.py)
  OUT/series_<mode>.json   per-frame errors and error by pixel age (chart 3)
  OUT/timing_<mode>.csv    frame times of geometric, pdfsim and hybrid at equal rpp, repeated and
                           interleaved (the frame-time ratios are read from it)
  OUT/scaling_<mode>.csv   timings over image size and light count (separate runs)
  OUT/neighbors_<mode>.csv the spatial pass over k = 0..8 neighbours, timed interleaved inside
                           one run per method (the sample's --neighbor-scaling-timing)
  OUT/targets_<mode>.md    issue 7's targets against the measured values
  charts                   docs/results/<mode>_*.png|svg when OUT is the repository's results/,
                           else OUT/charts/ (or --charts DIR)

  scripts/sweep.py --mode tiny|quick|study|full [--jobs N] [--scenes a,b] [--methods a,b]
  scripts/sweep.py --mode study --charts-only     # tables and charts again from the records
  scripts/sweep.py --mode full --dry-run          # the list of runs, nothing run

--jobs defaults to 1: the milliseconds are only worth reading on a quiet machine (each run records
the 1-minute load average at its start and the cores other processes kept busy during it; the CSV
has their means as load1 and others_cores). The sample picks the Vulkan
device as usual (VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json for lavapipe).
Exit status: 0, 1 when a run failed (logged in OUT/failed/<key>.txt; the rest goes on), 2 for a bad
command line.
"""
import argparse
import concurrent.futures
import datetime
import glob
import hashlib
import json
import os
import resource
import shutil
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_aggregate  # noqa: E402
import sweep_plan  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLE_REL = os.path.join("integration_samples", "vulkan_gbuffer", "pdfsim_vulkan_gbuffer")


def find_sample():
    """build/default's sample, else the newest one under build/*."""
    preferred = os.path.join(REPO, "build", "default", SAMPLE_REL)
    if os.access(preferred, os.X_OK):
        return preferred
    found = [p for p in glob.glob(os.path.join(REPO, "build", "*", SAMPLE_REL)) if os.access(p, os.X_OK)]
    return max(found, key=os.path.getmtime) if found else None


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sample", help="the pdfsim_vulkan_gbuffer binary (default: build/default's, else the newest build/*)")
    ap.add_argument("--out", default=os.path.join(REPO, "results"), help="output folder (default: results/)")
    ap.add_argument("--mode", default="quick", choices=sorted(sweep_plan.MODES),
                    help="tiny (CI, < 90 s), quick (< 10 min on 2 cores), study (docs/results.md), full; default quick")
    ap.add_argument("--jobs", type=int, default=1, help="runs at the same time (default 1: timings want a quiet machine)")
    ap.add_argument("--scenes", help="comma-separated subset of the mode's scenes")
    ap.add_argument("--methods", help="comma-separated subset of the mode's methods")
    ap.add_argument("--no-scaling", action="store_true", help="leave out the scaling part")
    ap.add_argument("--charts-only", action="store_true", help="run nothing; CSV, targets and charts from the records")
    ap.add_argument("--charts", help="chart folder (default: docs/results/ for results/, else OUT/charts)")
    ap.add_argument("--dry-run", action="store_true", help="print the runs and their count, run nothing")
    ap.add_argument("--run-timeout", type=float, default=1800.0, help="seconds before one run counts as failed (default 1800)")
    a = ap.parse_args(argv)
    if a.jobs < 1:
        ap.error("--jobs: must be >= 1, got %d" % a.jobs)
    if a.run_timeout <= 0:
        ap.error("--run-timeout: must be > 0")
    a.scene_list = _list_arg(ap, "--scenes", a.scenes, sweep_plan.SCENES)
    a.method_list = _list_arg(ap, "--methods", a.methods, sweep_plan.METHODS)
    if not a.dry_run and not a.charts_only:
        a.sample = a.sample or find_sample()
        if not a.sample:
            ap.error("--sample: no pdfsim_vulkan_gbuffer under build/*/%s; build it or name it" % os.path.dirname(SAMPLE_REL))
        if not (os.path.isfile(a.sample) and os.access(a.sample, os.X_OK)):
            ap.error("--sample: '%s' is not an executable file" % a.sample)
        a.sample = os.path.abspath(a.sample)
        with open(a.sample, "rb") as f:  # which build made a record (keys name the arguments only)
            a.sample_sha1 = hashlib.sha1(f.read()).hexdigest()[:16]
    a.out = os.path.abspath(a.out)
    if a.charts is None:
        same = os.path.realpath(a.out) == os.path.realpath(os.path.join(REPO, "results"))
        a.charts = os.path.join(REPO, "docs", "results") if same else os.path.join(a.out, "charts")
    return a


def _list_arg(ap, name, value, allowed):
    if value is None:
        return None
    items = [s for s in value.split(",") if s]
    bad = [s for s in items if s not in allowed]
    if bad or not items:
        ap.error("%s: unknown value(s) %s (allowed: %s)" % (name, ",".join(bad) or "''", ",".join(allowed)))
    return items


def is_picture(run):
    """Runs whose last-frame images chart 4 shows: contact, detail and glossy, 1 and 2 rpp, defaults,
    seed 1."""
    return (run["part"] == "main" and run["scene"] in sweep_plan.PICTURE_SCENES and run["seed"] == 1
            and run["variant"] == "default" and run["visibility"] == "reuse" and run["rpp"] in (1.0, 2.0)
            and run["normalization"] == "inv_m" and run["bias_correction"] == "off")


def _write_atomic(path, text):
    tmp = "%s.%d.tmp" % (path, os.getpid())
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def _busy_cpu_seconds():
    """CPU seconds all processes spent busy since boot (/proc/stat), or None off Linux."""
    try:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:9]]
    except (OSError, ValueError):
        return None
    user, nice, system, _idle, _iowait, irq, softirq, steal = v
    return (user + nice + system + irq + softirq + steal) / os.sysconf("SC_CLK_TCK")


def execute(run, args):
    """One sample run; returns (ok, seconds, message). The record is written last, so a run that
    is interrupted leaves no record and runs again on resume."""
    key = sweep_plan.config_key(run)
    work = os.path.join(args.out, "work", key)
    shutil.rmtree(work, ignore_errors=True)
    cache = os.path.join(args.out, "reference_cache")
    os.makedirs(cache, exist_ok=True)
    sample_args = sweep_plan.sample_args(run, cache)
    cmd = [args.sample] + sample_args + ["--out", work]
    load = os.getloadavg()
    busy0, child0 = _busy_cpu_seconds(), resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=args.run_timeout)
        rc, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, out, err = "timeout after %g s" % args.run_timeout, str(e.stdout or ""), str(e.stderr or "")
    wall = time.time() - t0
    busy1, child1 = _busy_cpu_seconds(), resource.getrusage(resource.RUSAGE_CHILDREN)
    # Cores the rest of the machine kept busy during the run: all busy CPU time minus the sample's
    # own (with --jobs > 1 the other runs of the sweep count as "others").
    own = (child1.ru_utime + child1.ru_stime) - (child0.ru_utime + child0.ru_stime)
    others = max(0.0, (busy1 - busy0 - own) / wall) if busy0 is not None and wall > 0 else None
    message = None
    rec = None
    if rc != 0:
        message = "exit status %s" % rc
    else:
        try:
            with open(os.path.join(work, "record.json")) as f:
                rec = json.load(f)
            if run["trace"]:
                sweep_aggregate.run_summary(rec)  # the trace is there and well formed
        except (OSError, ValueError) as e:
            message = "bad record: %s" % e
    if message:
        os.makedirs(os.path.join(args.out, "failed"), exist_ok=True)
        _write_atomic(os.path.join(args.out, "failed", key + ".txt"),
                      "%s\n%s\n--- stdout (tail)\n%s\n--- stderr (tail)\n%s\n" % (
                          message, " ".join(cmd), out[-3000:], err[-3000:]))
        return False, wall, message
    rec["sweep"] = {"key": key, "run": run, "sample_args": sweep_plan.sample_args(run, "<reference-cache>"),
                    "sample_sha1": args.sample_sha1,
                    "loadavg": list(load), "others_cores": others, "wall_s": wall, "cpus": os.cpu_count(),
                    "finished_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}
    if is_picture(run):
        pic = os.path.join(args.out, "pictures", key)
        os.makedirs(pic, exist_ok=True)
        for name in ("beauty.f32", "reference.f32"):
            if os.path.exists(os.path.join(work, name)):
                shutil.copyfile(os.path.join(work, name), os.path.join(pic, name))
    _write_atomic(os.path.join(args.out, "runs", key + ".json"), json.dumps(rec, sort_keys=True, separators=(",", ":")))
    stale = os.path.join(args.out, "failed", key + ".txt")
    if os.path.exists(stale):
        os.remove(stale)
    shutil.rmtree(work, ignore_errors=True)
    return True, wall, None


def _fmt_s(s):
    s = int(round(s))
    return "%dm%02ds" % (s // 60, s % 60) if s >= 60 else "%ds" % s


def run_all(runs, args):
    todo = [r for r in runs if not os.path.exists(os.path.join(args.out, "runs", sweep_plan.config_key(r) + ".json"))]
    configs = len({sweep_plan.config_key(sweep_plan.config_of(r)) for r in runs})
    print("sweep %s: %d runs (%d configurations) planned, %d recorded before, %d to run, %d job(s)" % (
        args.mode, len(runs), configs, len(runs) - len(todo), len(todo), args.jobs), flush=True)
    os.makedirs(os.path.join(args.out, "runs"), exist_ok=True)
    lock = threading.Lock()
    state = {"done": 0, "busy_s": 0.0, "failed": []}
    t_start = time.time()

    def one(run):
        ok, wall, msg = execute(run, args)
        with lock:
            state["done"] += 1
            state["busy_s"] += wall
            left = len(todo) - state["done"]
            eta = state["busy_s"] / state["done"] * left / args.jobs
            status = "%.1f s" % wall if ok else "FAILED (%s)" % msg
            if not ok:
                state["failed"].append(run)
            print("[%d/%d] eta %s  %s  %s" % (state["done"], len(todo), _fmt_s(eta), sweep_plan.describe(run), status),
                  flush=True)

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(one, r) for r in todo]
        try:
            for f in concurrent.futures.as_completed(futures):
                f.result()
        except KeyboardInterrupt:
            for f in futures:
                f.cancel()
            print("interrupted: the finished runs are kept; the same command resumes", flush=True)
            raise
    print("sweep %s: %d new runs in %s, %d failed" % (args.mode, len(todo) - len(state["failed"]),
                                                        _fmt_s(time.time() - t_start), len(state["failed"])), flush=True)
    return state["failed"]


def load_records(runs, out):
    pairs, missing = [], 0
    for r in runs:
        path = os.path.join(out, "runs", sweep_plan.config_key(r) + ".json")
        if not os.path.exists(path):
            missing += 1
            continue
        with open(path) as f:
            pairs.append((r, json.load(f)))
    return pairs, missing


def report(runs, args):
    import sweep_charts
    import sweep_targets
    pairs, missing = load_records(runs, args.out)
    if missing:
        print("warning: %d planned runs have no record; the tables leave them out" % missing, flush=True)
    main = [(r, rec) for r, rec in pairs if r["part"] == "main"]
    scale = [(r, rec) for r, rec in pairs if r["part"] == "scaling"]
    timing = [(r, rec) for r, rec in pairs if r["part"] == "timing"]
    rows = sweep_aggregate.config_rows(main)
    srows = sweep_aggregate.scaling_rows(scale)
    trows = sweep_aggregate.scaling_rows(timing)
    nrows = sweep_aggregate.neighbor_rows(scale)
    series = sweep_aggregate.series(main)
    csv_path = os.path.join(args.out, "sweep_%s.csv" % args.mode)
    sweep_aggregate.write_csv(csv_path, rows, sweep_aggregate.COLUMNS)
    sweep_aggregate.write_csv(os.path.join(args.out, "scaling_%s.csv" % args.mode), srows, sweep_aggregate.SCALING_COLUMNS)
    sweep_aggregate.write_csv(os.path.join(args.out, "timing_%s.csv" % args.mode), trows, sweep_aggregate.SCALING_COLUMNS)
    sweep_aggregate.write_csv(os.path.join(args.out, "neighbors_%s.csv" % args.mode), nrows, sweep_aggregate.NEIGHBOR_COLUMNS)
    _write_atomic(os.path.join(args.out, "series_%s.json" % args.mode), json.dumps(series, sort_keys=True, indent=1))
    # The charts and targets read the CSV back: they show what the file says.
    rows = sweep_aggregate.read_csv(csv_path)
    srows = sweep_aggregate.read_csv(os.path.join(args.out, "scaling_%s.csv" % args.mode))
    trows = sweep_aggregate.read_csv(os.path.join(args.out, "timing_%s.csv" % args.mode))
    nrows = sweep_aggregate.read_csv(os.path.join(args.out, "neighbors_%s.csv" % args.mode))
    _write_atomic(os.path.join(args.out, "targets_%s.md" % args.mode), sweep_targets.markdown(rows, srows, trows, nrows))
    pictures = [(r, os.path.join(args.out, "pictures", sweep_plan.config_key(r))) for r in runs if is_picture(r)]
    os.makedirs(args.charts, exist_ok=True)
    files = sweep_charts.all_charts(rows, series, srows, pictures, args.charts, args.mode, nrows)
    print("wrote %s (%d rows), timing_%s.csv (%d rows), scaling_%s.csv (%d rows), neighbors_%s.csv (%d rows), "
          "targets_%s.md, %d chart files in %s" % (csv_path, len(rows), args.mode, len(trows), args.mode, len(srows),
                                                    args.mode, len(nrows), args.mode, len(files), args.charts), flush=True)


def main(argv):
    args = parse_args(argv)
    runs = sweep_plan.plan(args.mode, args.scene_list, args.method_list, scaling=not args.no_scaling)
    if not runs:
        print("error: the filters leave no run in mode %s" % args.mode, file=sys.stderr)
        return 2
    if args.dry_run:
        for i, r in enumerate(runs):
            print("%4d %s %s" % (i + 1, sweep_plan.config_key(r), sweep_plan.describe(r)))
        print("%d runs, %d configurations" % (len(runs), len({sweep_plan.config_key(sweep_plan.config_of(r)) for r in runs})))
        return 0
    failed = [] if args.charts_only else run_all(runs, args)
    report(runs, args)
    return 1 if failed else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except KeyboardInterrupt:
        sys.exit(130)
