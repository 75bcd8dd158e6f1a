# Clearpath Robotics office (assets/cpr_office, BSD-3-Clause): meeting rooms, doorways, windows.
name: cpr_office
geometry:
  meshes:
    - file: ../assets/cpr_office/office.dae
      material: wall
grid:
  cell_m: 0.5
  altitude_m: 1.5
uav:
  radius_m: 0.2
# Starts in the west hall; targets in the east wing, the north room and the central room.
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
  - {name: east_wing, cell: [71, 20]}
  - {name: north_room, cell: [55, 40]}
  - {name: central_room, cell: [43, 31]}
