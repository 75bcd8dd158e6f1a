#!/usr/bin/env python3
"""Compares two drnsim result trees (run, experiment or sweep directories) for identical results.

Every file must be byte-identical, except JSON files, which are compared after removing what
measures time (keys ending in _s, per-second rates, timing.json) and what a newer drnsim adds to
a run record (checksum, artifacts). Exit 0 when identical, 1 otherwise, listing the files.

    tools/compare_results.py OLD_DIR NEW_DIR

Used to show that a change is bit-identical: e.g. `drnsim experiment all --mc 2` and
`drnsim run` with the old and the new build (docs/architecture.md).
"""
import json, os, sys
TIMING = {"wall_s", "world_build_s", "uav_steps_per_s", "uav_steps_per_cpu_s", "cpu_s", "build_s",
          "seconds", "elapsed_s", "date", "started", "finished_at", "runs_resumed", "timing", "world_build_cpu_s",
          "radar_cache"}  # radar_cache: how the world's cache filled (lazy, disk), not a result
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMING and not k.endswith("_s") and "per_s" not in k}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
a, b = sys.argv[1], sys.argv[2]
fa = sorted(os.path.relpath(os.path.join(d, f), a) for d, _, fs in os.walk(a) for f in fs)
fb = sorted(os.path.relpath(os.path.join(d, f), b) for d, _, fs in os.walk(b) for f in fs)
bad = 0
if fa != fb:
    print("file lists differ:", sorted(set(fa) ^ set(fb))[:20]); bad += 1
for f in sorted(set(fa) & set(fb)):
    if f.endswith("timing.json"): continue
    x = open(os.path.join(a, f), "rb").read(); y = open(os.path.join(b, f), "rb").read()
    if x == y: continue
    if f.endswith(".json"):
        try:
            jx, jy = json.loads(x), json.loads(y)
        except Exception:
            print("differs:", f); bad += 1; continue
        if isinstance(jx, dict): jx.pop("checksum", None); jx.pop("artifacts", None)
        if isinstance(jy, dict): jy.pop("checksum", None); jy.pop("artifacts", None)
        if strip(jx) == strip(jy): continue
    print("differs:", f); bad += 1
print(f"{len(fa)} files compared, {bad} differ")
sys.exit(1 if bad else 0)
