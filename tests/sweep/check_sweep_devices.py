#!/usr/bin/python3
"""tests/sweep/check_sweep_devices.py - scripts/sweep_devices.py on two real devices: the sweep.tiny
test's output (Debian's lavapipe) and a tiny sweep of the contact scene run here on the lavapipe
with ray queries (Mesa 25, scripts/install-deps.sh; --icd). Checks: the chart exists as PNG and
SVG; the table names both devices by their records (different drivers) and has a finite ratio row
per device, and the neighbours series of the device whose sweep timed it; the same configurations' SMAPE agree within 0.05 (same scene, seeds and reference
samples); bad command lines exit 2.
usage: check_sweep_devices.py --sample PATH --first DIR --icd FILE --out DIR
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(args, env=None):
    p = subprocess.run([sys.executable] + args, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout + p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sample", required=True)
    ap.add_argument("--first", required=True, help="sweep.tiny's output folder (the first device)")
    ap.add_argument("--icd", required=True, help="the second device's ICD file")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if not os.path.isfile(a.icd):
        print("FAIL the second device's ICD %s is missing: run scripts/install-deps.sh" % a.icd)
        return 1
    if not os.path.isfile(os.path.join(a.first, "sweep_tiny.csv")):
        print("FAIL %s has no sweep_tiny.csv (sweep.tiny runs first)" % a.first)
        return 1
    shutil.rmtree(a.out, ignore_errors=True)
    second = os.path.join(a.out, "second")
    env = dict(os.environ, VK_DRIVER_FILES=a.icd)
    rc, text = run([os.path.join(SCRIPTS, "sweep.py"), "--mode", "tiny", "--sample", a.sample, "--out", second,
                    "--scenes", "contact", "--no-scaling"], env)
    check(rc == 0, "the tiny sweep on the second device ran (exit %d)%s" % (rc, "" if rc == 0 else ":\n" + text[-2000:]))
    charts = os.path.join(a.out, "charts")
    rc, text = run([os.path.join(SCRIPTS, "sweep_devices.py"), "--mode", "tiny", a.first, second, "--charts", charts])
    check(rc == 0, "sweep_devices.py exit 0 (%d)%s" % (rc, "" if rc == 0 else ":\n" + text))
    for ext in ("png", "svg"):
        path = os.path.join(charts, "devices_tiny_ms_vs_smape." + ext)
        check(os.path.isfile(path) and os.path.getsize(path) > 1000, "chart " + path)
    md_path = os.path.join(charts, "devices_tiny.md")
    md = open(md_path).read() if os.path.isfile(md_path) else ""
    names = re.findall(r"^- device (\d): (.*)$", md, re.M)
    check(len(names) == 2, "the table names two devices: %s" % names)
    if len(names) == 2:
        check(names[0][1] != names[1][1], "the two devices' records differ (driver or shadow rays)")
        check("ray_query" in names[1][1], "the second device traced ray queries (the sample's auto mode)")
    for d in ("1", "2"):
        rows = re.findall(r"^\| %s \| (sweep rows|timing runs) \| contact \| ([0-9.]+) \| ([0-9.]+|-) \| ([0-9.]+) \|$" % d, md, re.M)
        check(len(rows) > 0, "device %s has contact ratio rows with a finite hybrid/geometric ratio" % d)
    # Device 1 is sweep.tiny's output, whose timing part has the paired spatial-pass timing (tiny:
    # hybrid against geometric only); device 2's sweep runs without the timing part.
    paired = re.findall(r"^\| 1 \| paired spatial pass \| contact \| 1 \| - \| ([0-9.]+) \|$", md, re.M)
    check(len(paired) == 1, "device 1 has the paired spatial-pass frame ratio of the hybrid")
    # Device 1's scaling part timed the neighbours (tiny: the hybrid); device 2 ran without it.
    nb = re.findall(r"^\| (\d) \| hybrid \| 64x48 \| 2 \| ([0-9.]+) \| (-?[0-9.]+) \| .* \|$", md, re.M)
    check([d for d, _, _ in nb] == ["1"], "the neighbours table has device 1's hybrid only: %s" % nb)
    gap = re.search(r"^\| (\d+) \| ([0-9.]+) \| ([0-9.]+) \|$", md, re.M)
    check(gap is not None and int(gap.group(1)) == 6, "6 configurations on both devices (contact: 3 methods x 2 rpp)")
    if gap:
        check(float(gap.group(2)) <= 0.05, "their SMAPE agree within 0.05 (largest gap %s)" % gap.group(2))
    for bad, needle in ((["--mode", "tiny", a.first], "two or more"),
                        (["--mode", "tiny", a.first, os.path.join(a.out, "missing")], "not a folder"),
                        (["--mode", "tiny", "--labels", "x", a.first, second], "--labels"),
                        (["--mode", "tiny", a.out, second], "no sweep_tiny.csv")):
        rc, text = run([os.path.join(SCRIPTS, "sweep_devices.py")] + bad)
        check(rc == 2 and needle in text, "bad command line %s: exit 2 naming '%s' (got %d: %s)" % (bad, needle, rc, text.strip()[-200:]))
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
