# The paper's headline comparison at this machine's scale (issue 22, item 5): on the three hand
# Block variants where the paper finds VDIFF-R's largest gains (its section 4.2: "the performance
# gains are significant in 3 variants of the challenging Hand Manipulate Block environments"; the
# text does not name them, so these are the issue's three: Block, BlockRotateXYZ and
# BlockRotateParallel), HER alone (random) against VDIFF-R with HER, 3 seeds, 1M steps, with the
# suite's recipe (base: suite.yaml; R = 0.2 x the episode length, the option's default). A random
# cell has the options of the suite's cell of the same task and seed but the hand's 1M budget, so
# it continues that run; only the vdiff-r cells are new.
#   goalbench sweep run configs/suite-headline.yaml --out results/suite-headline
#   goalbench report results/suite-headline --out R    # comparisons.md: VDIFF-R against HER
name: suite-headline
base: suite.yaml
families:
  Hand: {steps: 1000000}
grid:
  task: [HandManipulateBlock-v0, HandManipulateBlockRotateXYZ-v0, HandManipulateBlockRotateParallel-v0]
  method: [random, vdiff-r]
  seed: [1, 2, 3]
