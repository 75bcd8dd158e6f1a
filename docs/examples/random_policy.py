#!/usr/bin/env python3
"""A random policy on drnsim.ParallelEnv (docs/python.md): every live UAV picks one of its
open moves uniformly at random (the observation's action_mask), episodes end at the success
step or after K steps; prints each episode's length, k̂ and return, and saves the last frame.

    PYTHONPATH=build/release/python /usr/bin/python3 docs/examples/random_policy.py \\
        [--scene paper-single] [--episodes 3] [--seed 1] [--png frame.png]
"""

import argparse
import sys

import numpy as np

import drnsim


def run_episodes(env, episodes, seed):
    """Runs `episodes` episodes from reset(seed=seed); returns [(steps, khat, returns)]."""
    rng = np.random.default_rng(seed)
    results = []
    observations, infos = env.reset(seed=seed)
    for e in range(episodes):
        if e:
            observations, infos = env.reset()
        returns = dict.fromkeys(env.agents, 0.0)
        steps = 0
        while env.agents:
            actions = {}
            for agent in env.agents:
                open_moves = np.flatnonzero(observations[agent]["action_mask"])
                actions[agent] = int(rng.choice(open_moves)) if open_moves.size else 0
            observations, rewards, terminations, truncations, infos = env.step(actions)
            for agent, r in rewards.items():
                returns[agent] += r
            steps += 1
        results.append((steps, next(iter(infos.values()))["khat"], returns))
    return results


def main(argv=None):
    p = argparse.ArgumentParser(description="a random policy on drnsim.ParallelEnv")
    p.add_argument("--scene", default="paper-single")
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--png", default=None, help="save env.render() of the last step here")
    args = p.parse_args(argv)
    env = drnsim.ParallelEnv(args.scene)  # the default config: M = 2, K = 150, CC, ...
    for e, (steps, khat, returns) in enumerate(run_episodes(env, args.episodes, args.seed), 1):
        ret = ", ".join(f"{a} {r:.2f}" for a, r in returns.items())
        print(f"episode {e}: {steps} steps, k_hat {khat}, returns {ret}")
    if args.png:
        import matplotlib.pyplot as plt
        plt.imsave(args.png, env.render())
        print(f"last frame: {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
