# paper.yaml with a third learned cost beside the paper's two: the trajectory kind (issue 25), a
# Bayesian linear preference model on whole-motion descriptors (pace relative to the motion's own
# peak, pauses, surges, jerk, lift, pointing; core/motion_descriptors.h), with its own
# information-gain queries. Study 1 shows every style's featurized, neural and trajectory motion
# with SSD's; Study 2 ranks them. Over 5 seeds (tools/analyses/paper_seeds.py --experiment
# experiments/paper_whole_motion.yaml) in learn/README.md; ~30 s a run, videos off.
name: paper_whole_motion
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
costs: [featurized, neural, trajectory, ssd]
batch: 4
lambda: 1.0
T: 10
duration: 3.0
rater: {kind: simulated, beta: 5, lapse: 0.05}
neural: {hidden: [42, 21], outputs: 21, dropout: 0.1, rotations: 2}
video: off
evaluation:
  heldout_pairs: 60
  study1_participants: 60
  study2_participants: 30
