# Hand a bottle to the person standing at the far side of the table (their hand is at about
# (1.01, -0.32, 1.05)). The hand points towards the person (+x).
description: hand a bottle to a person
scene: handover
T: 10
duration: 3.0
instances:
  train:
    - name: table_left_to_person
      start: {ee: {position: [0.40, 0.35, 0.90], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.78, -0.28, 1.08], direction: [1, 0, 0]}}
    - name: table_near_to_person
      start: {ee: {position: [0.48, 0.18, 0.95], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.75, -0.20, 1.12], direction: [1, 0, 0]}}
    - name: table_right_to_person
      start: {ee: {position: [0.35, -0.40, 0.90], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.80, -0.32, 1.02], direction: [1, 0, 0]}}
  held_out:
    - name: held_out_table_to_person
      start: {ee: {position: [0.45, 0.28, 0.92], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.77, -0.25, 1.10], direction: [1, 0, 0]}}
generator:
  start: {min: [0.30, 0.00, 0.86], max: [0.55, 0.45, 1.00]}
  goal: {min: [0.70, -0.35, 1.00], max: [0.82, -0.15, 1.15]}
  orientation: {direction: [1, 0, 0]}
