#!/usr/bin/env python3
"""A tabular Q-learner written in Python on drnsim.ParallelEnv (docs/python.md).

It is the algorithm of drnsim's own IL and CC learners (docs/learning.md), written out:

- state = the UAV's cell, one table of N_cell x 4 per UAV (IL) or one for the team (CC);
- eq. 8:  Q(s,a) <- (1 - alpha) Q(s,a) + alpha (r + gamma max_a' Q(s',a')), alpha = 0.99,
  gamma = 0.9 (read from the env's config);
- epsilon-greedy with Table II's schedule (episodes e = 1..N_ep, steps k = 1..K): one uniform
  draw u; u < epsilon -> a uniformly random allowed action, else the greedy one, exact ties
  broken uniformly;
- a move the geometry blocks (observation["action_mask"][a] == 0) costs the obstacle penalty
  (-1) for (s, a) with s' = s and the UAV picks again among its open moves in the same step;
- a move refused because another UAV holds the cell (infos[agent]["moved"] is False) makes no
  update and the UAV stays: an env step's actions are given, so the learner cannot select again
  after a refusal, which is the CLI's `held_cell: stay` (the CLI's default, `reselect`, does;
  docs/model.md §5.5), so the CLI runs it is compared with set `held_cell: stay`; with
  `arrival: hover` the arriving UAV's last update bootstraps 0;
- episodes run their K steps (terminate_on_success=False), as the CLI's do; Q-tables persist
  across the episodes of a run; every run starts from zero tables.

Random numbers: ``rng="numpy"`` draws from NumPy generators of our own, so the SR curve is
a statistically independent replica of the CLI's (it matches within confidence intervals);
``rng="drnsim"`` draws from drnsim's own exploration streams (seed, run, uav, EXPLORATION), the
very numbers the C++ learner draws, so every run's success steps equal the CLI's exactly.

    /usr/bin/python3 docs/examples/q_learning.py --mc 6 --episodes 100 [--rng drnsim]

(with PYTHONPATH=build/release/python, or after `cmake --install`) prints both SR curves
side by side.
"""

import argparse
import json
import math
import os
import shutil
import sys
import tempfile

import numpy as np

import drnsim

# Table II (docs/model.md §5): epsilon per quarter of the episode, for the first half of the
# episodes, the second half, and the last episode.
EARLY = (0.8, 0.6, 0.4, 0.3)
LATE = (0.5, 0.3, 0.2, 0.1)
LAST = 0.0


def epsilon(e, k, num_episodes, num_steps):
    """Table II for episode e in 1..N_ep and step k in 1..K (docs/learning.md): e < N_ep/2
    early, N_ep/2 <= e < N_ep late, e = N_ep greedy; quarters 4k <= K, <= 2K, <= 3K, else."""
    if e == num_episodes:
        return LAST
    column = EARLY if 2 * e < num_episodes else LATE
    k4 = 4 * k
    if k4 <= num_steps:
        return column[0]
    if k4 <= 2 * num_steps:
        return column[1]
    return column[2] if k4 <= 3 * num_steps else column[3]


class NumpyDraws:
    """uniform01() and uniform_int(n) from a NumPy generator."""

    def __init__(self, seed):
        self._g = np.random.default_rng(seed)

    def uniform01(self):
        return float(self._g.random())

    def uniform_int(self, n):
        return int(self._g.integers(n))


def _select(row, allowed, eps, draws):
    """epsilon-greedy over the allowed actions (learning/policy.cc's draws: one uniform01
    always, one uniform_int for a random action or a tie of n >= 2); None if none allowed."""
    if not allowed:
        return None
    if draws.uniform01() < eps:
        return allowed[draws.uniform_int(len(allowed))]
    best, best_value = [], 0.0
    for a in allowed:
        v = row[a]
        if not best or v > best_value:
            best, best_value = [a], v
        elif v == best_value:
            best.append(a)
    return best[0] if len(best) == 1 else best[draws.uniform_int(len(best))]


def train_run(env, run, rng="numpy", learner_seed=0, stats=None):
    """One Monte Carlo run (N_ep episodes of K steps) of the config's cooperation scheme
    ("il" or "cc") on ``env``; returns k̂ per episode (-1: no success)."""
    cfg = env.config
    scheme = cfg["cooperation"]
    if scheme not in ("il", "cc"):
        raise ValueError(f"cooperation: got {scheme!r}, this example implements 'il' and 'cc'")
    if env.num_targets != 1:
        raise ValueError("this example learns one target (no task assignment, docs/model.md §6)")
    if env.terminate_on_success:
        raise ValueError("the learner needs ParallelEnv(..., terminate_on_success=False), "
                         "so that episodes run K steps as the CLI's do")
    alpha, gamma, penalty = cfg["alpha"], cfg["gamma"], env.obstacle_penalty
    hover = cfg["arrival"] == "hover"
    n_ep, n_steps, width = cfg["episodes"], cfg["steps"], env.width
    agents = env.possible_agents
    index = {a: i for i, a in enumerate(agents)}
    num_cells = env.width * env.height
    if scheme == "cc":
        shared = [[0.0] * 4 for _ in range(num_cells)]
        tables = [shared] * len(agents)
    else:
        tables = [[[0.0] * 4 for _ in range(num_cells)] for _ in agents]
    if rng == "drnsim":
        explore = drnsim.StreamPurpose.EXPLORATION.value
        draws = [drnsim.RandomStream(cfg["seed"], [run, i, explore]) for i in range(len(agents))]
    elif rng == "numpy":
        draws = [NumpyDraws([learner_seed, run, i]) for i in range(len(agents))]
    else:
        raise ValueError(f"rng: got {rng!r}, expected 'numpy' or 'drnsim'")

    def update(q, s, a, r, s_next):  # eq. 8; s_next None = terminal
        target = r if s_next is None else r + gamma * max(q[s_next])
        q[s][a] = (1.0 - alpha) * q[s][a] + alpha * target

    khat = []
    obs, infos = env.reset(seed=cfg["seed"], options={"run": run})
    for e in range(1, n_ep + 1):
        if e > 1:
            obs, infos = env.reset()
        k = 0
        while env.agents:
            k += 1
            eps = epsilon(e, k, n_ep, n_steps)
            actions, chosen, states = {}, {}, {}
            for agent in env.agents:  # UAV index order, as the C++ learner
                i = index[agent]
                o = obs[agent]
                x, y = o["cell"].tolist()
                s = y * width + x
                mask = o["action_mask"].tolist()
                q = tables[i]
                a = _select(q[s], [0, 1, 2, 3], eps, draws[i])
                if not mask[a]:  # blocked: penalty with s' = s, then pick again among open
                    update(q, s, a, penalty, s)
                    if stats is not None:
                        stats["obstacle_hits"] += 1
                    a = _select(q[s], [b for b in range(4) if mask[b]], eps, draws[i])
                chosen[agent], states[agent] = a, s
                actions[agent] = 0 if a is None else a  # boxed in: stays (a blocked move)
            obs, rewards, terms, truncs, infos = env.step(actions)
            for agent in actions:
                a = chosen[agent]
                if a is None:
                    continue
                if not infos[agent]["moved"]:  # refused: another UAV held the cell
                    if stats is not None:
                        stats["refused_moves"] += 1
                    continue
                x, y = obs[agent]["cell"].tolist()
                s_next = y * width + x
                terminal = hover and infos[agent]["hovering"]
                update(tables[index[agent]], states[agent], a, rewards[agent],
                       None if terminal else s_next)
        khat.append(next(iter(infos.values()))["khat"])
    return khat


def train(env, runs, rng="numpy", learner_seed=0, stats=None):
    """k̂[run][episode] for runs 0..runs-1."""
    return [train_run(env, r, rng, learner_seed, stats) for r in range(runs)]


# ---- comparing two sets of runs -------------------------------------------------------------

def first_success(khat, num_steps):
    """Per run, the first success instant t̂ = (e - 1) K + k̂ over the whole training (eq. 26's
    cumulative reading); inf for a run that never succeeded. The cumulative SR curve is a
    function of these alone."""
    out = []
    for ks in khat:
        t = [e * num_steps + k for e, k in enumerate(ks) if k > 0]
        out.append(t[0] if t else float("inf"))
    return out


def ks_two_sample(a, b):
    """Two-sample Kolmogorov-Smirnov test: (D, p) with the exact p-value for samples without
    ties (lattice-path count; with ties, such as runs that never succeed, it is conservative)."""
    n, m = len(a), len(b)
    points = sorted(set(a) | set(b))
    d = max(abs(sum(x <= v for x in a) / n - sum(x <= v for x in b) / m) for v in points)
    inside = [[0] * (m + 1) for _ in range(n + 1)]  # paths that keep |i/n - j/m| < d
    for i in range(n + 1):
        for j in range(m + 1):
            if abs(i / n - j / m) >= d - 1e-12:
                continue
            inside[i][j] = 1 if i == j == 0 else (
                (inside[i - 1][j] if i else 0) + (inside[i][j - 1] if j else 0))
    return d, 1.0 - inside[n][m] / math.comb(n + m, n)


def compare(khat_a, khat_b, num_steps, checkpoints=None, alpha=0.05):
    """Whether two sets of runs give the same cumulative SR curve (docs/python.md): the 95 %
    confidence intervals of SR (drnsim.sr_curves, as drnsim run reports them) overlap at the
    checkpoint episodes (default: N_ep/4, N_ep/2, 3N_ep/4, N_ep), and a two-sample KS test on
    the first-success instants does not reject at level alpha. Returns a dict with the verdict
    and the figures."""
    a = drnsim.sr_curves(khat_a, num_steps)["cumulative"]
    b = drnsim.sr_curves(khat_b, num_steps)["cumulative"]
    n_ep = len(a)
    if checkpoints is None:
        checkpoints = sorted({max(1, n_ep * q // 4) for q in (1, 2, 3, 4)})
    rows = []
    for e in checkpoints:
        (ma, la, ha), (mb, lb, hb) = a[e - 1], b[e - 1]
        rows.append({"episode": e, "a": (ma, la, ha), "b": (mb, lb, hb),
                     "overlap": la <= hb and lb <= ha})
    d, p = ks_two_sample(first_success(khat_a, num_steps), first_success(khat_b, num_steps))
    overlap_all = all(a[e, 1] <= b[e, 2] and b[e, 1] <= a[e, 2] for e in range(n_ep))
    return {"agree": all(r["overlap"] for r in rows) and p >= alpha, "checkpoints": rows,
            "ks_d": d, "ks_p": p, "overlap_every_episode": overlap_all,
            "sr_a": a, "sr_b": b}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scene", default="paper-single")
    p.add_argument("--mc", type=int, default=6)
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--steps", type=int, default=150)
    p.add_argument("--cooperation", default="il", choices=["il", "cc"])
    p.add_argument("--rng", default="numpy", choices=["numpy", "drnsim"])
    p.add_argument("--seed", type=int, default=1, help="config seed (radio, radar streams)")
    p.add_argument("--learner-seed", type=int, default=0, help="NumPy streams (rng=numpy)")
    args = p.parse_args(argv)
    settings = dict(episodes=args.episodes, steps=args.steps, cooperation=args.cooperation,
                    seed=args.seed, held_cell="stay")
    scene = drnsim.load_scene(args.scene)
    env = drnsim.ParallelEnv(scene, terminate_on_success=False,
                             observation_keys=("cell", "action_mask"), **settings)
    khat = train(env, args.mc, rng=args.rng, learner_seed=args.learner_seed)
    out = tempfile.mkdtemp(prefix="drnsim-q-")
    try:
        drnsim.run(scene, mc=args.mc, out=out, **settings)
        cli = [json.load(open(os.path.join(out, "runs", f"run_{r:05d}.json")))["khat"]
               for r in range(args.mc)]
    finally:
        shutil.rmtree(out, ignore_errors=True)
    c = compare(khat, cli, args.steps)
    print(f"SR (cumulative, eq. 26) with 95 % CI, N_MC = {args.mc}, N_ep = {args.episodes}, "
          f"{args.cooperation}, rng = {args.rng}")
    print(f"{'episode':>7}  {'Python learner':>24}  {'drnsim run (C++)':>24}")
    for e in range(args.episodes):
        (m, lo, hi), (mc_, lc, hc) = c["sr_a"][e], c["sr_b"][e]
        print(f"{e + 1:>7}  {m:.3f} [{lo:.3f}, {hi:.3f}]{'':>6}  {mc_:.3f} [{lc:.3f}, {hc:.3f}]")
    print(f"KS on first-success instants: D = {c['ks_d']:.3f}, p = {c['ks_p']:.3f}; CIs overlap "
          f"at episodes {[r['episode'] for r in c['checkpoints'] if r['overlap']]} of "
          f"{[r['episode'] for r in c['checkpoints']]}; at every episode: "
          f"{c['overlap_every_episode']}")
    if args.rng == "drnsim":
        print(f"identical k̂ in every run and episode: {khat == cli}")
    print("agree" if c["agree"] else "DISAGREE")
    return 0


if __name__ == "__main__":
    sys.exit(main())
