# A small room for the sweep tests (tests/sweep): 12 x 7 cells of 0.5 m with one inner wall,
# two UAV starts and one target, so that a world builds in a fraction of a second.
name: sweep-room
geometry:
  plans:
    - ascii: |
        ############
        #A....#...S#
        #.....#....#
        #..........#
        #B.........#
        #..........#
        ############
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
