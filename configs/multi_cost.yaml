# multi-cost (paper Fig. 4b / Fig. 6): two soft walls span the whole corridor, so no
# deformation-free path exists. Each wall has a grey part and a blue part of half the sensitivity;
# the blue parts are off the straight line, so raising p moves the path onto them.
# 8 mm voxels, 30 x 60 x 30 = 54 000 voxels.
name: multi_cost
description: two full-width soft walls, grey (S=2) and blue (S=1) parts; rigid 48 mm cube
grid:
  origin: [0.0, 0.0, 0.0]
  size: [0.24, 0.48, 0.24]
  resolution: 0.008
materials:
  grey: {deformability: 0.5, sensitivity: 2.0}
  blue: {deformability: 0.5, sensitivity: 1.0}
environment:
  - name: wall1_grey
    shape: box
    size: [0.176, 0.016, 0.24]
    pose: {position: [0.088, 0.168, 0.12]}
    material: grey
  - name: wall1_blue
    shape: box
    size: [0.064, 0.016, 0.24]
    pose: {position: [0.208, 0.168, 0.12]}
    material: blue
  - name: wall2_grey
    shape: box
    size: [0.176, 0.016, 0.24]
    pose: {position: [0.152, 0.328, 0.12]}
    material: grey
  - name: wall2_blue
    shape: box
    size: [0.064, 0.016, 0.24]
    pose: {position: [0.032, 0.328, 0.12]}
    material: blue
robot:
  shape: box
  size: [0.048, 0.048, 0.048]
  material: rigid
start: {position: [0.12, 0.04, 0.12]}
goal: {position: [0.12, 0.44, 0.12]}
planner:
  name: astar
  params: {p: 0.5}
variants:
  hard_robot_soft_env: {}
  soft_robot_soft_env: {robot: {deformability: 0.5, sensitivity: 2.0}}
  soft_robot_hard_env:   # rigid walls: a soft robot pays its own S; grey/blue no longer differ
    robot: {deformability: 0.5, sensitivity: 2.0}
    materials: {grey: {deformability: 0.0, sensitivity: 2.0}, blue: {deformability: 0.0, sensitivity: 1.0}}
  hard_robot_hard_env: {materials: {grey: rigid, blue: rigid}}   # no feasible path at all
