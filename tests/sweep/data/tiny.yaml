# The sweep of the MPI tests (tests/sweep/mpi_sweep_test.sh): 2 x 2 points of a cartesian grid,
# 3 Monte Carlo runs each = 12 units of a few hundredths of a second on a small room.
scene: room.yaml
set:
  episodes: 10
  steps: 60
  radar:
    noise: "off"
mc_runs: 3
seed: 5
grid:
  cooperation: [il, cc]
  xi: [0, 0.3]
