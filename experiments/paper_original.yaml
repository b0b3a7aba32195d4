# The paper's design (Zhou and Dragan, IROS 2018, Sections II-III): happy, sad and hesitant, each
# learned as a featurized and a neural cost from 16, 16 and 15 pairwise labels in batches of 4,
# on carry, place and handover with held-out start/goal pairs; the SSD baseline; Study 1 with 60
# participants (20 per task, task between subjects) and Study 2 with 30 (all within).
# Simulated raters and participants stand in for the paper's people.
# This file keeps the paper's learning procedure: random perturbation queries and the network's
# Glorot start with weight decay 1e-4 (paper.yaml uses stylecost's defaults instead). The
# featurized fit is the posterior's mean direction in both (featurized.estimate: map for the MAP).
name: paper_original
seed: 1
tasks:
  - task: carry
  - task: place
  - task: handover
styles:
  - name: happy
    labels: 16
    features: [radius, height, orientation]
  - name: sad
    labels: 16
    features: [radius, height, orientation]
  - name: hesitant
    labels: 15
    features: [radius, height, orientation, velocity]
costs: [featurized, neural, ssd]
batch: 4
lambda: 1.0
T: 10
duration: 3.0
rater: {kind: simulated, beta: 5, lapse: 0.05}
queries: {strategy: random}
neural: {hidden: [42, 21], outputs: 21, dropout: 0.1, rotations: 2, l2: 1e-4, output_init: 1, output_bias: 0}
video: off
evaluation:
  heldout_pairs: 60
  study1_participants: 60
  study2_participants: 30
