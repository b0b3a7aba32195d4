# Kinova Jaco 2, 7-DOF spherical wrist (j2s7s300): link lengths from Kinova's published DH
# table, capsule collision shapes (jaco7.xml gives the figures). Angles in radians.
name: jaco7
model: jaco7.xml
source: Kinova Jaco 2 7-DOF spherical-wrist (j2s7s300) DH table, Kinova user guide
end_effector: {site: ee}   # hand centre; z axis: where the hand points
base: {site: base}         # radius and height features are measured from here
home: [0, 0.6, 0, 1.6, 0, 0.9, 0]   # a comfortable posture in front of the robot (IK seed)
