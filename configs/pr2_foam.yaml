# PR2 foam (paper §IV-B): foam blocks glued on a rigid backing board, a cylinder moved through
# them, 5 mm voxels. Two rows of blocks leave gaps on alternating sides, like the triple wall.
name: pr2_foam
description: foam blocks on a rigid backing, cylinder object, 5 mm voxels
grid:
  origin: [0.0, 0.0, 0.0]
  size: [0.20, 0.30, 0.06]        # 40 x 60 x 12 voxels
  resolution: 0.005
materials:
  foam: {deformability: 0.6, sensitivity: 1.0}
environment:
  - name: backing
    shape: box
    size: [0.20, 0.30, 0.01]
    pose: {position: [0.10, 0.15, 0.005]}
    material: rigid
  - name: row1
    shape: box
    size: [0.14, 0.03, 0.05]
    pose: {position: [0.07, 0.115, 0.035]}
    material: foam
  - name: row2
    shape: box
    size: [0.14, 0.03, 0.05]
    pose: {position: [0.13, 0.195, 0.035]}
    material: foam
robot:
  shape: cylinder                 # vertical cylinder, r = 15 mm, h = 30 mm
  radius: 0.015
  height: 0.03
  material: rigid
start: {position: [0.10, 0.03, 0.035]}
goal: {position: [0.10, 0.27, 0.035]}
planner:
  name: astar
  params: {p: 0.5}
variants:
  hard_robot_soft_env: {}
  soft_robot_soft_env: {robot: {deformability: 0.5, sensitivity: 2.0}}
  soft_robot_hard_env: {robot: {deformability: 0.5, sensitivity: 2.0}, materials: {foam: rigid}}
  hard_robot_hard_env: {materials: {foam: rigid}}
