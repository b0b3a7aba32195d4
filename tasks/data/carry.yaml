# Carry a cup (held upright: hand points forward, its x axis up) from one side of the table to
# the other, around the vase in the middle. Positions: world frame, metres.
description: carry a cup across the table around a vase
scene: carry
T: 10
duration: 3.0
instances:
  train:
    - name: left_to_right
      start: {ee: {position: [0.42, 0.36, 0.92], quat: [0, 0.7071068, 0, 0.7071068]}}
      goal: {ee: {position: [0.42, -0.36, 0.92], quat: [0, 0.7071068, 0, 0.7071068]}}
    - name: right_to_left_far
      start: {ee: {position: [0.48, -0.32, 0.92], quat: [0, 0.7071068, 0, 0.7071068]}}
      goal: {ee: {position: [0.50, 0.34, 0.94], quat: [0, 0.7071068, 0, 0.7071068]}}
    - name: near_to_left
      start: {ee: {position: [0.30, -0.20, 0.95], quat: [0, 0.7071068, 0, 0.7071068]}}
      goal: {ee: {position: [0.45, 0.40, 0.88], quat: [0, 0.7071068, 0, 0.7071068]}}
  held_out:
    - name: held_out_left_to_right
      start: {ee: {position: [0.50, 0.32, 0.90], quat: [0, 0.7071068, 0, 0.7071068]}}
      goal: {ee: {position: [0.38, -0.40, 0.94], quat: [0, 0.7071068, 0, 0.7071068]}}
    - name: held_out_home_to_right
      start: {joints: {jaco7: [0.9, 0.6, 0, 1.6, 0, 0.9, 0], panda: [0.9, -0.785, 0, -2.356, 0, 1.571, 0.785],
                         ur5e: [0.9, -1.9, 1.9, -1.57, -1.57, 0]}}
      goal: {ee: {position: [0.50, -0.35, 0.90], quat: [0, 0.7071068, 0, 0.7071068]}}
generator:
  start: {min: [0.30, 0.22, 0.86], max: [0.60, 0.45, 1.00]}
  goal: {min: [0.30, -0.45, 0.86], max: [0.60, -0.22, 1.00]}
  orientation: {quat: [0, 0.7071068, 0, 0.7071068]}
