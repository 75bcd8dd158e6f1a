# The TurtleBot3 house (assets/turtlebot3_house, Apache-2.0, ROBOTIS): a Gazebo SDF world read
# through libsdformat (docs/scene-format.md, "geometry.sdf_world"): model://turtlebot3_house
# from the models/ folder, 54 box collisions for the walls, furniture boxes and meshes. Its
# two Fuel includes (ground plane, sun) cannot be fetched offline and give a warning each.
name: turtlebot3_house
geometry:
  sdf_world: ../assets/turtlebot3_house/worlds/turtlebot3_house.world
  model_paths: [../assets/turtlebot3_house/models]
  geometry_source: collision
  materials_by_name:
    - {pattern: "*::Wall_*", material: wall}
grid:
  # 61 x 43 cells over the 15.15 m x 10.70 m house. At 0.5 m the doorways (0.8-0.9 m, not aligned
  # with the cells) close and the south room is cut off from the rest (`drnsim scene info` shows
  # the regions); at 0.25 m the house is one region, and the sphere sweeps (r = 0.2 m > Δ/2)
  # decide the moves beside walls.
  cell_m: 0.25
  altitude_m: 1.0  # above the tables (0.78 m), below the walls (2.5 m)
uav:
  radius_m: 0.2
# Starts in the large south room; the target in the north-east room.
uavs:
  - {cell: [21, 11]}
  - {cell: [25, 11]}
targets:
  - {name: north_east, cell: [58, 38]}
