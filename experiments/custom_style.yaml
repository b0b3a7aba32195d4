# A style of your own: "excited". Its featurized cost uses height and the per-step velocities;
# its simulated rater (and the simulated study participants) see an excited motion as one that
# rises above the straight path, moves fast and surges more than once. Trait weights are per
# unit of each trait (learn/raters.h): intensity = sum of weight x trait, higher = more excited.
name: custom_style
seed: 7
tasks:
  - task: carry
  - task: handover
styles:
  - name: excited
    labels: 24
    features: [height, velocity]
    rater:
      kind: simulated
      beta: 3
      lapse: 0.1
      traits: {lift: 10, peak_speed: 1.5, speed_peaks: 1}
  - name: sad
    labels: 16
costs: [featurized, neural, ssd]
video: fast
evaluation:
  heldout_pairs: 40
  study1_participants: 40
  study2_participants: 20
