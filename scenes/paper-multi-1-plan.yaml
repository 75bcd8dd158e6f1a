# paper-multi-1 from the ASCII plan instead of the mesh (same building, same placements).
name: paper-multi-1-plan
geometry:
  plans:
    - ascii_file: ../assets/paper/paper-building.txt
      wall_height_m: 3.0
grid:
  cell_m: 0.5
  altitude_m: 1.5
uavs:
  - {cell: [3, 2], heading_deg: 0}
  - {cell: [4, 2], heading_deg: 0}
targets:
  - {name: T1, cell: [14, 16], power_dbm: 10}
  - {name: T2, cell: [16, 5], power_dbm: 10}
