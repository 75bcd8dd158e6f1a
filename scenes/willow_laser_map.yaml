# The Willow Garage building as a real robot's laser map (assets/willow_laser_map, BSD,
# turtlebot_navigation): ROS map_server PGM + YAML at 0.10 m, extruded into 2.5 m walls.
name: willow_laser_map
geometry:
  plans:
    - ros_map: ../assets/willow_laser_map/willow-2010-02-18-0.10.yaml
      unknown: wall   # the laser never saw inside walls or outside the building
      wall_height_m: 2.5
grid:
  cell_m: 0.5
  altitude_m: 1.2
uav:
  radius_m: 0.2
# Starts in the south corridor; targets at the north end of the part of the building the starts
# reach (77 moves) and in the west wing. At Δ = 0.5 m the laser map's narrow doorways close, and
# the north corridor (1,144 free cells) is cut off from the south part: `drnsim scene info` lists it.
uavs:
  - {cell: [57, 16]}
  - {cell: [58, 16]}
targets:
  - {name: north, cell: [68, 67]}
  - {name: west, cell: [31, 59]}
