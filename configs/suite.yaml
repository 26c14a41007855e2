# The suite's learning table: every paper task trained with SAC+HER, one recipe for all, at the
# budget this 2-core machine affords (Fetch, Panda and mazes 300k; the hand 500k, where Plappert
# et al.'s 1-CPU curves end), 3 seeds. The recipe is the paper's setting (episodes end on success)
# plus what the learner issue found necessary on FetchPush: the HER baselines' action_l2 = 1 and
# random_eps = 0.3, and energy-prioritised replay (Zhao & Tresp 2018). The mazes' goals are 2-D
# points with no height, which energy replay cannot weigh, so they replay uniformly.
#   goalbench sweep run configs/suite.yaml --out results/suite
name: suite
defaults:
  her: true
  terminate_on_success: true
  method: random
  action_l2: 1
  random_action_prob: 0.3
  replay_priority: energy
  eval_every: 10000
  eval_episodes: 50
families:
  Fetch: {steps: 300000}
  Hand: {steps: 500000}
  Panda: {steps: 300000}
  Maze: {steps: 300000, replay_priority: uniform}
grid:
  task: [FetchPush-v1, FetchSlide-v1, FetchPickAndPlace-v1, HandReach-v0, HandManipulateBlock-v0,
         HandManipulateBlockRotateZ-v0, HandManipulateBlockRotateParallel-v0, HandManipulateBlockRotateXYZ-v0,
         HandManipulateEgg-v0, HandManipulateEggRotate-v0, HandManipulatePen-v0, HandManipulatePenRotate-v0,
         PandaFlip-v3, PandaStack-v3, MazeA-v0, MazeB-v0, MazeC-v0]
  seed: [1, 2, 3]
