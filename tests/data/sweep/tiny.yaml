# The base experiment of the sweep tests: one style, the featurized cost and SSD, one task,
# 8 labels from the simulated rater; no plots (each point takes about 2 s).
name: tiny
seed: 1
tasks:
  - task: carry
styles:
  - name: happy
    labels: 8
costs: [featurized, ssd]
batch: 4
evaluation:
  heldout_pairs: 8
  study1_participants: 6
  study2_participants: 3
output:
  plots: false
  report: false
