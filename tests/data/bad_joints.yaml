scene: carry
instances:
  held_out:
    - name: short
      start: {joints: [0, 0.6, 0]}
      goal: {joints: [0.9, 0.6, 0, 1.6, 0, 0.9, 0]}
