"""Bad input raises ValueError with a clear message (drnsim::InputError becomes ValueError)."""

import numpy as np
import pytest

import drnsim


@pytest.fixture(scope="module")
def env(tiny_scene):
    return drnsim.ParallelEnv(tiny_scene, steps=20)


def test_out_of_range_actions_name_the_agent(env):
    env.reset(seed=1)
    for bad in (4, -1, 7, 2**40, np.int64(9)):
        with pytest.raises(ValueError, match=r"actions: key 'uav1': got -?\d+, expected an "
                                             r"action in 0\.\.3 \(0 right, 1 left, 2 up, 3 down\)"):
            env.step({"uav0": 0, "uav1": bad})
    # nothing happened: the episode is still at step 0
    _, _, _, _, infos = env.step({"uav0": 0, "uav1": 0})
    assert infos["uav0"]["step"] == 1


def test_non_integer_actions(env):
    env.reset(seed=1)
    for bad in (1.5, "2", None, [1]):
        with pytest.raises(ValueError, match=r"actions: key 'uav0': got .*expected an action in "
                                             r"0\.\.3"):
            env.step({"uav0": bad, "uav1": 0})
    env.step({"uav0": np.int32(1), "uav1": np.array(2)})  # NumPy integers are fine


def test_wrong_and_missing_agents(env):
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"unknown agent 'uav7'; the agents are \['uav0', 'uav1'\]"):
        env.step({"uav0": 0, "uav1": 0, "uav7": 0})
    with pytest.raises(ValueError, match=r"unknown agent 0"):
        env.step({0: 1, 1: 1})
    with pytest.raises(ValueError, match=r"no action for \['uav1'\]; every live agent"):
        env.step({"uav0": 0})
    with pytest.raises(ValueError, match=r"expected a dict \{agent: action\}"):
        env.step([0, 0])
    for what in (env.observation_space, env.action_space):
        with pytest.raises(ValueError, match=r"unknown agent 'uav2'"):
            what("uav2")


def test_step_outside_an_episode(tiny_scene):
    e = drnsim.ParallelEnv(tiny_scene, steps=3, terminate_on_success=False)
    with pytest.raises(ValueError, match=r"no live agents.*call reset\(\) first"):
        e.step({"uav0": 0, "uav1": 0})
    e.reset(seed=1)
    for _ in range(3):
        e.step({a: 0 for a in e.agents})
    assert e.agents == []
    with pytest.raises(ValueError, match=r"no live agents"):
        e.step({"uav0": 0, "uav1": 0})
    # the core refuses too, naming the limit
    with pytest.raises(ValueError, match=r"step: got a step after the episode's 3 steps"):
        e._core.step([0, 0])
    with pytest.raises(ValueError, match=r"state: no episode yet"):
        drnsim.ParallelEnv(tiny_scene).state()


def test_bad_reset_arguments(env):
    with pytest.raises(ValueError, match=r"reset: seed: got -1, expected an integer in 0\.\."):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match=r"reset: seed: got 1\.5"):
        env.reset(seed=1.5)
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['episode'\], expected 'run'"):
        env.reset(options={"episode": 3})
    with pytest.raises(ValueError, match=r"options\['run'\]: got -2"):
        env.reset(options={"run": -2})


def test_bad_config(tiny_scene, tiny_path):
    with pytest.raises(ValueError, match=r"cooperation"):
        drnsim.ParallelEnv(tiny_scene, cooperation="nonsense")
    with pytest.raises(ValueError, match=r"episodes"):
        drnsim.ParallelEnv(tiny_scene, episodes=0)
    with pytest.raises(ValueError, match=r"bogus"):
        drnsim.ParallelEnv(tiny_scene, bogus=1)
    with pytest.raises(ValueError, match=r"noise"):
        drnsim.ParallelEnv(tiny_scene, radar_noise="loud")
    with pytest.raises(ValueError, match=r"uavs"):
        drnsim.ParallelEnv(tiny_scene, uavs=3)  # the scene has two starts
    with pytest.raises(ValueError, match=r"config: got int"):
        drnsim.ParallelEnv(tiny_scene, 5)
    with pytest.raises(ValueError, match=r"expected a string, a number or a bool"):
        drnsim.ParallelEnv(tiny_scene, cooperation=["il"])
    with pytest.raises(ValueError, match=r"observation_keys: unknown \['lidar'\]"):
        drnsim.ParallelEnv(tiny_scene, observation_keys=["cell", "lidar"])
    with pytest.raises(ValueError, match=r"render_mode"):
        drnsim.ParallelEnv(tiny_scene, render_mode="human")
    with pytest.raises(ValueError, match=r"such_config\.yaml"):
        drnsim.ParallelEnv(tiny_scene, "/no/such_config.yaml")


def test_bad_scene():
    with pytest.raises(ValueError, match=r"neither a scene file nor a built-in scene name.*"
                                         r"paper-single"):
        drnsim.load_scene("no-such-scene")
    with pytest.raises(ValueError, match=r"no-such-scene"):
        drnsim.ParallelEnv("no-such-scene")


def test_bad_helpers():
    with pytest.raises(ValueError, match=r"at most 4 keys"):
        drnsim.RandomStream(1, [1, 2, 3, 4, 5])
    with pytest.raises(ValueError, match=r"1 <= n < 2\^32"):
        drnsim.RandomStream(1, []).uniform_int(0)
    with pytest.raises(ValueError, match=r"episode in 1\.\.10 and step in 1\.\.150"):
        drnsim.epsilon(11, 1, 10, 150)
    with pytest.raises(ValueError, match=r"-1 \(no success\) or a step in 1\.\.150"):
        drnsim.sr_curves([[0, 5]], 150)
    with pytest.raises(ValueError, match=r"2 episodes, as khat\[0\]"):
        drnsim.sr_curves([[1, 5], [3]], 150)
    with pytest.raises(ValueError, match=r"resume=DIR alone"):
        drnsim.run(config={"episodes": 1}, resume="/tmp")
