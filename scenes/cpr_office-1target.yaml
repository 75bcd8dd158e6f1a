# cpr_office with one target (the `office` experiment's Fig. 11 setting, docs/experiments.md):
# the same Clearpath Robotics office mesh (assets/cpr_office, BSD-3-Clause), grid and eight UAV
# starts as cpr_office.yaml, and only its central_room target. Why that one: it is the nearest
# of the three (shortest grid paths 37–45 cells from the starts, against 50–58 for north_room
# and 58–66 for east_wing), which keeps K and the cost tractable, and, like S in paper-single,
# it sits in a closed room out of sight of the starts, entered through a doorway (the shortest
# path is 8 cells longer than the Manhattan distance).
name: cpr_office-1target
geometry:
  meshes:
    - file: ../assets/cpr_office/office.dae
      material: wall
grid:
  cell_m: 0.5
  altitude_m: 1.5
uav:
  radius_m: 0.2
# Starts in the west hall, as in cpr_office.yaml: a mission with M UAVs uses the first M.
uavs:
  - {cell: [14, 25]}
  - {cell: [16, 25]}
  - {cell: [18, 25]}
  - {cell: [20, 25]}
  - {cell: [14, 23]}
  - {cell: [16, 23]}
  - {cell: [18, 23]}
  - {cell: [20, 23]}
targets:
  - {name: central_room, cell: [43, 31]}
