# What each of the suite's fixed recipe options changes (issue 22, "the setting"): the suite's
# recipe and budget (inherited from suite.yaml) on FetchPush-v1, once as it is (the suite's own
# FetchPush cell, results/suite) and once with each option back at the learner's default: no action
# penalty (action_l2 = 0), no uniformly random actions (random_action_prob = 0), and uniform replay
# instead of energy-prioritised. Issue 3's single runs of these (docs/results.md, "Learner") were
# made with episodes running to their step limit; these are in the suite's setting.
#   goalbench sweep run configs/suite-ablation.yaml --out results/suite-ablation
name: suite-ablation
base: suite.yaml
cells:
  - {task: FetchPush-v1, seed: 1, action_l2: 0}
  - {task: FetchPush-v1, seed: 1, random_action_prob: 0}
  - {task: FetchPush-v1, seed: 1, replay_priority: uniform}
