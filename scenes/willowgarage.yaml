# Willow Garage offices, Menlo Park (assets/willowgarage, CC-BY-3.0, Nate Koenig / OSRF).
# The visual mesh: walls, door gaps and the floor (no ceiling), COLLADA in inches, Z_UP.
name: willowgarage
geometry:
  meshes:
    - file: ../assets/willowgarage/willowgarage_visual.dae
      material: wall
grid:
  cell_m: 0.5
  altitude_m: 1.5
uav:
  radius_m: 0.2
# Starts in the large open room west of the centre; targets in three distant offices.
uavs:
  - {cell: [28, 61]}
  - {cell: [30, 61]}
  - {cell: [32, 61]}
  - {cell: [34, 61]}
  - {cell: [28, 59]}
  - {cell: [30, 59]}
  - {cell: [32, 59]}
  - {cell: [34, 59]}
targets:
  - {name: north_east, cell: [90, 77]}
  - {name: south_east, cell: [86, 13]}
  - {name: west, cell: [6, 47]}
