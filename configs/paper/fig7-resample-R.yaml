# The paper's Figure 7: VDIFF-R with HER at resampling intervals R = 1, 5, 10, 20 and the episode
# length (no resampling within an episode, the standard practice), on the 12 Fetch and hand tasks
# of the figure, 3 seeds. Episodes end on success (paper section 2.1). Budgets as in fig4-her.yaml.
#   goalbench sweep run configs/paper/fig7-resample-R.yaml --out runs/fig7 [--scale 0.002]
name: fig7-resample-R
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
grid:
  task: [FetchPush-v1, FetchSlide-v1, FetchPickAndPlace-v1, HandReach-v0, HandManipulateBlock-v0,
         HandManipulateBlockRotateZ-v0, HandManipulateBlockRotateParallel-v0, HandManipulateBlockRotateXYZ-v0,
         HandManipulateEgg-v0, HandManipulateEggRotate-v0, HandManipulatePen-v0, HandManipulatePenRotate-v0]
  resample_every: [1, 5, 10, 20, episode_length]
  seed: [1, 2, 3]
