# hector_gazebo_worlds small indoor scenario (assets/hector_small_indoor, BSD, TU Darmstadt):
# several small connected rooms; a tiny, fast test case. The model is a solid block with the
# rooms cut out, so cells inside the block are occupied (docs/grid.md).
name: hector_small_indoor
geometry:
  meshes:
    - file: ../assets/hector_small_indoor/small_indoor_scenario.dae
      material: wall
grid:
  cell_m: 0.5
  altitude_m: 1.0
uav:
  radius_m: 0.2
# Starts in the large west room; the target at the east end of the corridor, 17 moves away. The
# rooms beyond it are cut off at Δ = 0.5 m (the door is narrower than a cell: `drnsim scene info`
# lists them as unreachable regions); at cell_m 0.25 they are connected.
uavs:
  - {cell: [6, 8]}
  - {cell: [8, 8]}
targets:
  - {name: east, cell: [23, 8]}
