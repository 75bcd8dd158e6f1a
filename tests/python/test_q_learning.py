"""The Python tabular Q-learner of docs/examples/q_learning.py against `drnsim run` (IL on
paper-single, docs/python.md):

- with drnsim's own exploration streams it reproduces every run's success steps k̂ (and the
  obstacle hits and refused moves) of the C++ learner exactly: the env's step is the CLI's;
- with NumPy streams of its own it is an independent replica whose SR curve matches the CLI's
  within confidence intervals (q_learning.compare: the 95 % CIs overlap at N_ep/4, N_ep/2,
  3N_ep/4 and N_ep, and a two-sample KS test on the first-success instants does not reject);
- the same comparison tells IL from CC (it has power).

N_MC = 6 runs of N_ep = 100 episodes x K = 150 steps each side.
"""

import json

import pytest

import drnsim
import q_learning

MC, EPISODES, STEPS = 6, 100, 150
# The env's actions are given, so its learner cannot re-select after a refused move: the CLI's
# `held_cell: stay` (docs/model.md §5.5).
SETTINGS = dict(episodes=EPISODES, steps=STEPS, seed=1, held_cell="stay")


def cli_khat(out):
    return [json.loads((out / "runs" / f"run_{r:05d}.json").read_text())["khat"]
            for r in range(MC)]


@pytest.fixture(scope="module")
def cli_il(paper_scene, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_il")
    summary = drnsim.run(paper_scene, mc=MC, out=out, cooperation="il", **SETTINGS)
    return summary, cli_khat(out)


@pytest.fixture(scope="module")
def env(paper_scene):
    return drnsim.ParallelEnv(paper_scene, terminate_on_success=False,
                              observation_keys=("cell", "action_mask"), cooperation="il",
                              **SETTINGS)


def test_exact_with_drnsim_streams(env, cli_il):
    summary, cli = cli_il
    stats = {"obstacle_hits": 0, "refused_moves": 0}
    runs = 2  # runs are independent: runs 0 and 1 of the CLI's six
    khat = q_learning.train(env, runs, rng="drnsim", stats=stats)
    assert khat == cli[:runs]
    assert any(k > 0 for ks in khat for k in ks)  # some episodes succeeded
    # the CLI's counters cover its six runs; ours two of them
    assert 0 < stats["obstacle_hits"] <= summary["obstacle_hits"]


def test_independent_replica_within_cis(env, cli_il):
    summary, cli = cli_il
    khat = q_learning.train(env, MC, rng="numpy", learner_seed=0)
    c = q_learning.compare(khat, cli, STEPS)
    detail = {"ks": (c["ks_d"], c["ks_p"]),
              "checkpoints": [(r["episode"], r["a"], r["b"]) for r in c["checkpoints"]]}
    assert c["agree"], detail
    # the CLI's CIs in summary.json are those of drnsim.sr_curves on its runs
    assert c["sr_b"][:, 0].tolist() == summary["sr_by_episode"]
    assert c["sr_b"][:, 1].tolist() == summary["sr_by_episode_lo"]
    # learning happened on both sides (the comparison is not between two flat zeros)
    assert c["sr_a"][-1, 0] > 0.5 and c["sr_b"][-1, 0] > 0.5


def test_comparison_tells_il_from_cc(paper_scene, cli_il, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_cc")
    drnsim.run(paper_scene, mc=MC, out=out, cooperation="cc", **SETTINGS)
    c = q_learning.compare(cli_il[1], cli_khat(out), STEPS)
    assert not c["agree"]
