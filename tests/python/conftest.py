"""Fixtures of the drnsim Python tests (docs/python.md). Run through CTest (tests/python/
CMakeLists.txt sets PYTHONPATH to the build tree's module and docs/examples), or by hand:

    PYTHONPATH=build/release/python:docs/examples /usr/bin/python3 -m pytest tests/python
"""

import pytest

import drnsim

# A small room (4 x 6 free cells): worlds build in well under a second. The target S is 1 m
# from A and 1.4 m from B, inside the 2 m success distance.
TINY = """name: tiny
geometry:
  plans:
    - ascii: |
        ########
        #A.S...#
        #......#
        #B.....#
        ########
      wall_height_m: 3
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
"""

# A corridor whose target is far from the UAVs (no success within a few steps), and a room with
# two targets.
FAR = """name: far
geometry:
  plans:
    - ascii: |
        ################
        #A............S#
        #B.............#
        ################
      wall_height_m: 3
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
"""

TWO_TARGETS = """name: two-targets
geometry:
  plans:
    - ascii: |
        ##########
        #A......S#
        #........#
        #B......T#
        ##########
      wall_height_m: 3
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
  - {mark: T}
"""


def _write(tmp_path_factory, name, text):
    path = tmp_path_factory.mktemp("scenes") / f"{name}.yaml"
    path.write_text(text)
    return str(path)


@pytest.fixture(scope="session")
def tiny_path(tmp_path_factory):
    return _write(tmp_path_factory, "tiny", TINY)


@pytest.fixture(scope="session")
def far_path(tmp_path_factory):
    return _write(tmp_path_factory, "far", FAR)


@pytest.fixture(scope="session")
def two_targets_path(tmp_path_factory):
    return _write(tmp_path_factory, "two-targets", TWO_TARGETS)


@pytest.fixture(scope="session")
def tiny_scene(tiny_path):
    return drnsim.load_scene(tiny_path)


@pytest.fixture(scope="session")
def paper_scene():
    return drnsim.load_scene("paper-single")
