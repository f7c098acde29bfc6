"""One traced run of the Vulkan sample, cached, and the per-frame means the stability tests take;
shared by scripts/measure_visibility_change.py and scripts/measure_history_grid.py."""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
# The scenes of tests/stability_sample; 96x64 and 256 reference samples as there
# (tests/stability_sample/stability_support.hpp kReferenceSamples).
STABILITY_SCENES = os.path.join(HERE, "..", "tests", "stability_sample", "scenes")
STABILITY_SIZE = (96, 64)
STABILITY_REFERENCE_SAMPLES = 256


def run(exe, out, scene, args, frames, seed, size=STABILITY_SIZE, warmup=0, trace=STABILITY_REFERENCE_SAMPLES, cache=None):
    """record.json of `exe --scene scene args` with the trace, run once into OUT/<name> and read back
    afterwards. `scene` is a built-in name or a path; the reference cache defaults to OUT/reference_cache."""
    base = os.path.basename(scene).replace(".json", "")
    d = os.path.join(out, "_".join([base, "seed%d" % seed] + [a.strip("-").replace(" ", "") for a in args]))
    rec = os.path.join(d, "record.json")
    if not os.path.exists(rec):
        cache = cache or os.path.join(out, "reference_cache")
        os.makedirs(cache, exist_ok=True)
        cmd = [exe, "--scene", scene, "--width", str(size[0]), "--height", str(size[1]), "--frames", str(frames),
               "--warmup", str(warmup), "--seed", str(seed)] + args
        cmd += ["--trace-reference", str(trace), "--reference-cache", cache, "--out", d]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stdout[-2000:]))
    with open(rec) as f:
        return json.load(f)


def masked_mean(r, field, pixels, first, last):
    """Pixel-weighted mean of a per-frame field over frames first..last (-1 when no pixel counts)."""
    s = n = 0.0
    for f in r["trace"]["frames"]:
        if first <= f["frame"] <= last and f[pixels] > 0:
            s += f[field] * f[pixels]
            n += f[pixels]
    return s / n if n > 0 else -1.0


def frame_mean(r, field, first, last):
    v = [f[field] for f in r["trace"]["frames"] if first <= f["frame"] <= last]
    return sum(v) / len(v)
