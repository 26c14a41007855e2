# The paper's Figure 4 (and Figures 1, 2, 5): SAC+HER, the six methods, on the 17 tasks, 6 seeds.
# Its setting (paper section 2.1, A.1): episodes end on success; -R methods resample every
# R = 0.2 x episode length (resample_every 0 is that default); evaluation every 10k steps.
# Budgets are read off the x-axes of the paper's Figure 7 (Fetch 0.5M; the hand 1M, the pens 4M);
# the paper gives none for Panda and the mazes: 0.5M and 0.2M here are this suite's choice.
#   goalbench sweep run configs/paper/fig4-her.yaml --out runs/fig4 [--scale 0.002]
name: fig4-her
defaults:
  her: true
  terminate_on_success: true
  eval_every: 10000
  eval_episodes: 50
families:
  Fetch: {steps: 500000}
  Hand: {steps: 1000000}
  HandManipulatePen: {steps: 4000000}
  Panda: {steps: 500000}
  Maze: {steps: 200000}
grid:
  task: [FetchPush-v1, FetchSlide-v1, FetchPickAndPlace-v1, HandReach-v0, HandManipulateBlock-v0,
         HandManipulateBlockRotateZ-v0, HandManipulateBlockRotateParallel-v0, HandManipulateBlockRotateXYZ-v0,
         HandManipulateEgg-v0, HandManipulateEggRotate-v0, HandManipulatePen-v0, HandManipulatePenRotate-v0,
         PandaFlip-v3, PandaStack-v3, MazeA-v0, MazeB-v0, MazeC-v0]
  method: [random, random-r, vds, vds-r, vdiff, vdiff-r]
  seed: [1, 2, 3, 4, 5, 6]
