# Universal Robots UR5e (6-DOF) with a simple two-finger tool: UR's published DH parameters,
# joint and torque limits (ur5e.xml gives the figures); capsule collision shapes around the links.
name: ur5e
model: ur5e.xml
source: Universal Robots, DH parameters for calculations of kinematics and dynamics (UR5e); UR5e technical specifications (limits)
end_effector: {site: ee}   # between the tool's fingertips; z axis: where the tool points
base: {body: base}
home: [0, -1.9, 1.9, -1.57, -1.57, 0]
ignore_collisions: [[base, shoulder_link]]   # the shoulder sits on the base by design
# Set back 12 cm from the scene's mount point: the UR5e's shoulder offset and wrist keep its hand
# from points close in front of its own base (place's nearest start is 0.36 m out, 0.11 m up).
mount: {pos: [-0.12, 0, 0]}
