# What one training run costs here, for `goalbench sweep plan`: env steps per second of a run of
# the suite's recipe (2 threads: --envs 2 collecting, the two-thread SAC update), alone on the
# machine below, read from the env_steps_per_s column of its metrics.csv. The longest matching
# task-id prefix wins. Methods that score candidate goals cost more per step: the factors are
# measured on FetchPush (R = 10, 1000 candidates, docs/results.md).
machine: "2-core AMD EPYC VM, 24 GiB RAM (the development machine), 2026-12-19"
threads_per_run: 2
env_steps_per_second:
  # Measured 2026-12-19, each alone: the last 2k of a 6k-step run of the recipe (ones marked *
  # are 10k-step rows of the suite's own runs). The update dominates: the physics is ~5-20%.
  Fetch: 466          # FetchPush-v1
  Hand: 349           # HandReach-v0 * (results/suite)
  HandManipulate: 364 # HandManipulateBlock-v0
  Panda: 410          # PandaStack-v3
  Maze: 492           # MazeA-v0 (uniform replay)
method_cost:
  random: 1.0
  random-r: 1.0
  vdiff: 1.16
  vdiff-r: 1.28       # FetchPush: 1,078 s against random-r's 843 s for 300k (docs/results.md)
  vds: 1.28           # not measured: taken as vdiff-r's
  vds-r: 1.28
