# The README's default experiment: two styles, both cost types and the SSD baseline, on two
# tasks, with the paper's label budget. Finishes in well under a minute on 2 cores.
name: quickstart
seed: 1
tasks:
  - task: carry
  - task: handover
styles:
  - name: happy
    labels: 32
  - name: sad
    labels: 32
costs: [featurized, neural, ssd]
batch: 4
lambda: 1.0
video: off
evaluation:
  heldout_pairs: 40
  study1_participants: 40
  study2_participants: 20
