#!/usr/bin/env python3
"""Step rate of drnsim.ParallelEnv.step() against the C++ step it wraps (docs/performance.md,
"Python binding").

Both sides run the same world (paper-single, M = 2, K = 150, IS recorded in no episode), the
same seed and the same action sequence (RandomStream(1, {0, 99}).uniform_int(4), as
bench/bench_python_ref.cc), and start a new episode every K steps:

- Python: ``env.step({"uav0": a0, "uav1": a1})`` with prebuilt action dicts, returning the full
  observations (range-angle matrices, beliefs, ...; ``--keys all``) or only cell and
  action_mask (``--keys minimal``), rewards, flags and infos; ``env.reset()`` when the episode
  ends. Timed in thread CPU time.
- C++: ``mission::MissionRun::Step(actions)`` in a C++ loop inside the same process on the same
  world (``_drnsim.Env.bench_steps``), without Python and without copying observations; timed
  in thread CPU time.

The two alternate round by round (``--rounds``), so that the host's drift cancels out of the
per-round ratio = Python rate / C++ rate; the median ratio is the figure.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python.py [--noise on|off|both]
"""

import argparse
import json
import statistics
import sys
import time

import numpy as np

import drnsim


MINIMAL = ("cell", "action_mask")


def measure(noise, keys, steps, rounds, seed=1):
    env = drnsim.ParallelEnv("paper-single", terminate_on_success=False, uavs=2, steps=150,
                             episodes=100000, is_episodes="none", radar_noise=noise,
                             observation_keys=None if keys == "all" else MINIMAL)
    k = env.num_steps
    draws = drnsim.RandomStream(1, [0, 99])
    rows = 20000
    acts = np.array([[draws.uniform_int(4) for _ in range(2)] for _ in range(rows)],
                    dtype=np.int32)
    dicts = [{"uav0": int(a[0]), "uav1": int(a[1])} for a in acts]
    out = []
    for _ in range(rounds):
        env.reset(seed=seed)
        t0 = time.thread_time()
        for s in range(steps):
            if s and s % k == 0:
                env.reset()
            env.step(dicts[s % rows])
        py_s = time.thread_time() - t0
        cpp_s = env._core.bench_steps(acts, steps, seed)
        out.append({"python_steps_per_s": steps / py_s, "cpp_steps_per_s": steps / cpp_s,
                    "ratio": cpp_s / py_s})
    ratios = [r["ratio"] for r in out]
    return {
        "noise": noise,
        "observation_keys": keys,
        "steps_per_round": steps,
        "rounds": rounds,
        "python_steps_per_s": statistics.median(r["python_steps_per_s"] for r in out),
        "cpp_steps_per_s": statistics.median(r["cpp_steps_per_s"] for r in out),
        "python_us_per_step": 1e6 / statistics.median(r["python_steps_per_s"] for r in out),
        "cpp_us_per_step": 1e6 / statistics.median(r["cpp_steps_per_s"] for r in out),
        "ratio_median": statistics.median(ratios),
        "ratio_min": min(ratios),
        "ratio_max": max(ratios),
        "world_build_s": env.world_build_s,
    }


def main(argv=None):
    p = argparse.ArgumentParser(description="drnsim.ParallelEnv.step() vs MissionRun::Step")
    p.add_argument("--noise", choices=["on", "off", "both"], default="both")
    p.add_argument("--keys", choices=["all", "minimal", "both"], default="both",
                   help="observation entries: all, or only cell + action_mask")
    p.add_argument("--steps", type=int, default=6000, help="team steps per round (40 episodes)")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    results = [measure(n, k, args.steps, args.rounds)
               for n in (["on", "off"] if args.noise == "both" else [args.noise])
               for k in (["all", "minimal"] if args.keys == "both" else [args.keys])]
    if args.json:
        print(json.dumps(results, indent=2))
        return 0
    print(f"{'radar noise':>11}  {'observations':>12}  {'Python steps/s':>14}  {'C++ steps/s':>12}  "
          f"{'Python us':>9}  {'C++ us':>7}  {'ratio (median [min, max])':>26}")
    for r in results:
        print(f"{r['noise']:>11}  {r['observation_keys']:>12}  {r['python_steps_per_s']:>14,.0f}  {r['cpp_steps_per_s']:>12,.0f}"
              f"  {r['python_us_per_step']:>9.1f}  {r['cpp_us_per_step']:>7.1f}  "
              f"{r['ratio_median']:.3f} [{r['ratio_min']:.3f}, {r['ratio_max']:.3f}]")
    return 0


if __name__ == "__main__":
    sys.exit(main())
