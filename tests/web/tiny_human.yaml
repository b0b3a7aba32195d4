# A small experiment with a person as the rater, for the browser tests: one style, the
# featurized cost and SSD, one task, three batches of 4 labels; fast videos for the study.
name: tiny_human
seed: 3
tasks:
  - task: carry
styles:
  - name: happy
    labels: 12
    rater: {kind: human}
costs: [featurized, ssd]
batch: 4
video: fast
evaluation:
  heldout_pairs: 8
  study1_participants: 6
  study2_participants: 3
