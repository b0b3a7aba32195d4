# Place a box from the table into the upper compartment of the cabinet (opening faces the
# robot; compartment x 0.66..0.94, y -0.42..0.02, z 1.00..1.32). The hand points forward (+x).
description: put a box into a cabinet
scene: place
T: 10
duration: 3.0
instances:
  train:
    - name: table_left_to_shelf
      start: {ee: {position: [0.45, 0.25, 0.95], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.74, -0.18, 1.14], direction: [1, 0, 0]}}
    - name: table_front_to_shelf_right
      start: {ee: {position: [0.35, 0.10, 0.86], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.72, -0.30, 1.10], direction: [1, 0, 0]}}
    - name: table_right_to_shelf_left
      start: {ee: {position: [0.30, -0.40, 0.90], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.74, -0.10, 1.14], direction: [1, 0, 0]}}
  held_out:
    - name: held_out_table_to_shelf
      start: {ee: {position: [0.45, 0.30, 0.90], direction: [1, 0, 0]}}
      goal: {ee: {position: [0.73, -0.16, 1.13], direction: [1, 0, 0]}}
generator:
  start: {min: [0.30, 0.15, 0.86], max: [0.55, 0.45, 1.00]}
  goal: {min: [0.70, -0.30, 1.08], max: [0.76, -0.10, 1.16]}
  orientation: {direction: [1, 0, 0]}
