# Franka Emika Panda (7-DOF) with the Franka Hand: Franka's published DH parameters, joint and
# torque limits (panda.xml gives the figures); capsule collision shapes around the links.
name: panda
model: panda.xml
source: Franka Control Interface documentation, Robot and interface specifications (DH table, limits); Gaz et al. 2019 (masses)
end_effector: {site: ee}   # the TCP between the fingertips; z axis: where the hand points
base: {body: link0}        # radius and height features are measured from the base's origin
home: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]   # Franka's "ready" posture (IK seed)
ignore_collisions: [[link0, link1]]   # the shoulder housing sits on the base by design
