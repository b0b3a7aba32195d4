scene: handover
instances:
  train:
    - name: too_far
      start: {joints: [0.9, 0.6, 0, 1.6, 0, 0.9, 0]}
      goal: {ee: {position: [2.5, 0.0, 1.0], direction: [1, 0, 0]}}
