# The paper's Figure 8: VDIFF-R with HER, learning progress from the target critics (the paper's
# choice) against the online ones, on the 17 tasks, 6 seeds. Setting and budgets as fig4-her.yaml.
#   goalbench sweep run configs/paper/fig8-target-values.yaml --out runs/fig8 [--scale 0.002]
name: fig8-target-values
defaults:
  her: true
  terminate_on_success: true
  method: vdiff-r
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
  lp_values: [target, online]
  seed: [1, 2, 3, 4, 5, 6]
