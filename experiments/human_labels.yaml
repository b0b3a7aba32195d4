# A person teaches the robot "sad": `stylecost run experiments/human_labels.yaml` (or
# `stylecost label` on any experiment file) serves the labeling page at http://127.0.0.1:8080/
# and learns the featurized and neural costs from its answers (16 each, in batches of 4; both
# jobs' queries are on the page). Then it plans the held-out start/goal pairs, renders study
# videos, and runs the simulated studies; `stylecost study out/runs/human_labels` serves the
# study pages to people, and `stylecost study out/runs/human_labels --export` adds their results
# to the report.
name: human_labels
seed: 1
tasks:
  - task: carry
  - task: place
  - task: handover
styles:
  - name: sad
    labels: 16
    rater: {kind: human}
costs: [featurized, neural, ssd]
batch: 4
video: study
evaluation:
  heldout_pairs: 40
  study1_participants: 30
  study2_participants: 15
