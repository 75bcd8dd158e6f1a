"""drnsim from Python (docs/python.md): scenes as NumPy arrays, a multi-agent environment in
the shape of PettingZoo's Parallel API whose step is drnsim's C++ step, and ``drnsim run``.

    import drnsim
    scene = drnsim.load_scene("paper-single")
    env = drnsim.ParallelEnv(scene, cooperation="il", episodes=15)
    observations, infos = env.reset(seed=1)
    observations, rewards, terminations, truncations, infos = env.step(
        {a: env.action_space(a).sample() for a in env.agents})
    summary = drnsim.run(scene, mc=6, episodes=15, cooperation="il")
"""

import json
import os
import shutil
import tempfile

from . import _config, _drnsim
from ._drnsim import RandomStream, Scene, StreamPurpose, epsilon, sr_curves
from .env import OBSERVATION_KEYS, ParallelEnv
from .spaces import Box, Dict, Discrete

__version__ = _drnsim.version()

__all__ = ["OBSERVATION_KEYS", "Box", "Dict", "Discrete", "ParallelEnv", "RandomStream", "Scene", "StreamPurpose",
           "epsilon", "load_scene", "run", "sr_curves"]


def load_scene(path):
    """A scene file or built-in name (``paper-single``, ...) -> Scene: ``ground_truth``
    ((height, width) uint8, [y][x], row 0 at y = 0), ``free_cells``, ``uav_starts``,
    ``target_cells``, ``target_positions_m``, ``radio`` and ``radar`` parameters, ..."""
    return _drnsim.load_scene(os.fspath(path))


def run(scene=None, config=None, *, out=None, seed=None, mc=None, threads=None, resume=None,
        quiet=True, **overrides):
    """``drnsim run [SCENE] [--config FILE] [--set k=v]... [--out DIR] [--seed S] [--mc N]
    [--threads N] [--resume DIR]`` in-process; returns summary.json as a dict.

    ``scene``: a Scene, a file or a built-in name (default: the config's, else paper-single);
    ``config`` and ``overrides`` as for ParallelEnv. ``out``: the result directory (default: a
    temporary one, removed after reading the summary). ``quiet=False`` prints progress on
    stderr and the SR table on stdout, as the CLI does.
    """
    if resume is not None:
        if config is not None or out is not None:
            raise ValueError("run: resume=DIR alone (the directory's config.yaml is used), "
                             "not with config or out")
        out = os.fspath(resume)
    path, sets = _config.to_overrides(config, overrides)
    if seed is not None:
        sets.append(f"seed={int(seed)}")
    if mc is not None:
        sets.append(f"mc_runs={int(mc)}")
    scene_obj, scene_name = None, ""
    if isinstance(scene, Scene):
        scene_obj = scene
    elif scene is not None:
        scene_name = os.fspath(scene)
    keep = out is not None
    out_dir = os.fspath(out) if keep else tempfile.mkdtemp(prefix="drnsim-run-")
    try:
        table = _drnsim.run(scene_obj, scene_name, path, sets, out_dir, resume is not None,
                            int(threads or 0), not quiet)
        with open(os.path.join(out_dir, "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
    finally:
        if not keep:
            shutil.rmtree(out_dir, ignore_errors=True)
    if not quiet:
        print(table, end="")
    return summary
