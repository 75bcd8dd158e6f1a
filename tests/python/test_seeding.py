"""Seeding reproduces an episode exactly; the mapping of reset() onto (seed, run, episode)
(docs/python.md, "Seeding")."""

import numpy as np
import pytest

import drnsim


def rollout(env, seed=None, options=None, steps=25, policy_seed=0):
    """(observations, rewards, infos) of every step after reset(seed, options), with actions
    drawn from a fixed NumPy generator (blocked moves included)."""
    rng = np.random.default_rng(policy_seed)
    obs, infos = env.reset(seed=seed, options=options)
    trace = [(obs, {}, infos)]
    for _ in range(steps):
        if not env.agents:
            break
        obs, rew, term, trunc, infos = env.step({a: int(rng.integers(4)) for a in env.agents})
        trace.append((obs, rew, infos))
    return trace


def same(t1, t2):
    if len(t1) != len(t2):
        return False
    for (o1, r1, i1), (o2, r2, i2) in zip(t1, t2):
        if r1 != r2 or set(o1) != set(o2):
            return False
        for a in o1:
            if any(not np.array_equal(o1[a][k], o2[a][k]) for k in o1[a]):
                return False
            if {k: v for k, v in i1[a].items() if k != "found"} != \
               {k: v for k, v in i2[a].items() if k != "found"}:
                return False
    return True


@pytest.fixture(scope="module")
def env(tiny_scene):
    return drnsim.ParallelEnv(tiny_scene, episodes=3, steps=25, terminate_on_success=False)


def test_same_seed_same_episode(env, tiny_scene):
    a = rollout(env, seed=5)
    rollout(env, seed=9)  # something else in between
    b = rollout(env, seed=5)
    assert same(a, b)
    # and in another env on the same scene and config
    other = drnsim.ParallelEnv(tiny_scene, episodes=3, steps=25, terminate_on_success=False)
    assert same(a, rollout(other, seed=5))
    assert a[0][2]["uav0"]["run"] == 0 and a[0][2]["uav0"]["episode"] == 1


def test_other_seed_other_episode(env):
    a, b = rollout(env, seed=5), rollout(env, seed=6)
    assert not same(a, b)  # the radar noise and the shadowing differ
    ra = np.stack([o["uav0"]["range_angle"] for o, _, _ in a[1:]])
    rb = np.stack([o["uav0"]["range_angle"] for o, _, _ in b[1:]])
    assert not np.array_equal(ra, rb)


def test_reset_walks_episodes_then_runs(env):
    _, infos = env.reset(seed=5)
    seen = [(infos["uav0"]["run"], infos["uav0"]["episode"])]
    for _ in range(4):
        _, infos = env.reset()
        seen.append((infos["uav0"]["run"], infos["uav0"]["episode"]))
    # 3 episodes per run (the config's episodes), then the next run
    assert seen == [(0, 1), (0, 2), (0, 3), (1, 1), (1, 2)]
    _, infos = env.reset(options={"run": 4})
    assert (infos["uav0"]["run"], infos["uav0"]["episode"]) == (4, 1)
    _, infos = env.reset()
    assert (infos["uav0"]["run"], infos["uav0"]["episode"]) == (4, 2)


def test_run_option_reproduces_and_differs(env):
    a = rollout(env, seed=5, options={"run": 2})
    b = rollout(env, seed=5, options={"run": 2})
    c = rollout(env, seed=5, options={"run": 3})
    assert same(a, b) and not same(a, c)
    # options={"run": r} alone keeps the last seed
    d = rollout(env, options={"run": 2})
    assert same(a, d)


def test_later_episodes_reproduce_too(env):
    def two(seed):
        first = rollout(env, seed=seed)
        second = rollout(env)  # episode 2 of the same run, after the same episode 1
        return first, second
    a1, a2 = two(11)
    b1, b2 = two(11)
    assert same(a1, b1) and same(a2, b2) and not same(a1, a2)
    assert a2[0][2]["uav0"]["episode"] == 2


def test_seed_of_the_config_is_the_default(tiny_scene):
    e1 = drnsim.ParallelEnv(tiny_scene, seed=21, steps=25)
    e2 = drnsim.ParallelEnv(tiny_scene, steps=25)
    assert same(rollout(e1), rollout(e2, seed=21))
    assert same(rollout(e1, options={"run": 1}), rollout(e2, seed=21, options={"run": 1}))


def test_random_streams():
    r1, r2 = drnsim.RandomStream(1, [0, 1, 2]), drnsim.RandomStream(1, [0, 1, 2])
    xs = [r1.uniform01() for _ in range(100)]
    assert xs == [r2.uniform01() for _ in range(100)]
    assert all(0.0 <= x < 1.0 for x in xs)
    r3 = drnsim.RandomStream(1, [0, 1, 3])
    assert [r3.uniform01() for _ in range(5)] != xs[:5]
    ints = [r1.uniform_int(3) for _ in range(300)]
    assert set(ints) == {0, 1, 2}
    assert drnsim.StreamPurpose.EXPLORATION.value == 1
