"""The GIL is released while the C++ step runs (and while worlds are built and runs run)."""

import threading
import time

import drnsim


def test_step_releases_the_gil(tiny_scene):
    env = drnsim.ParallelEnv(tiny_scene, episodes=1000, steps=50, terminate_on_success=False)
    core = env._core  # the C++ side of env.step
    core.reset(None, None)
    stop = threading.Event()
    refused = []

    def other():
        # Runs only when the stepping thread does not hold the GIL; if that happens inside a
        # step (GIL released), the env refuses a second caller.
        while not stop.is_set():
            try:
                core.reset(None, None)
            except RuntimeError as e:
                refused.append(str(e))

    t = threading.Thread(target=other)
    t.start()
    try:
        deadline = time.time() + 20
        while not refused and time.time() < deadline:
            for _ in range(200):
                try:
                    core.step([0, 0])
                except RuntimeError as e:  # the other thread was inside its reset
                    refused.append(str(e))
                except ValueError:
                    core.reset(None, None)  # the episode's K steps are done
    finally:
        stop.set()
        t.join()
    assert refused and "two threads at once" in refused[0]


def test_run_releases_the_gil(tiny_scene):
    result = {}

    def work():
        t0 = time.perf_counter()
        drnsim.run(tiny_scene, mc=4, episodes=100, steps=50, threads=1)
        result["s"] = time.perf_counter() - t0

    t = threading.Thread(target=work)
    t.start()
    gaps, last = [], time.perf_counter()
    while t.is_alive():
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
        sum(range(100))
    t.join()
    # the main thread kept running: no pause anywhere near the length of the run
    assert result["s"] > 0.05 and max(gaps) < 0.5 * result["s"], (max(gaps), result["s"])
