# 6-DOF wall (paper Fig. 8, §IV-C): a rigid vertical wall with two square holes, both smaller than
# the robot, the right one 12.5 % larger (72 mm vs 64 mm: the cheaper way). The robot is a soft
# 80 mm cube of 1000 voxels (10 x 10 x 10 at 8 mm) whose 2 x 2 x 2 centre is rigid, so it can
# neither go around the wall (it spans the whole grid) nor through it: it must squeeze through a hole.
name: wall_6dof
description: rigid wall with holes of 64 and 72 mm; soft 80 mm cube with a rigid 16 mm core
grid:
  origin: [0.0, 0.0, 0.0]
  size: [0.40, 0.40, 0.40]        # 50 x 50 x 50 voxels
  resolution: 0.008
  outside: infeasible
environment:
  # the wall occupies y in [0.192, 0.208]; hole A: x [0.088, 0.152], z [0.168, 0.232];
  # hole B: x [0.240, 0.312], z [0.160, 0.232]
  - {name: below, shape: box, size: [0.40, 0.016, 0.160], pose: {position: [0.200, 0.2, 0.080]}, material: rigid}
  - {name: above, shape: box, size: [0.40, 0.016, 0.168], pose: {position: [0.200, 0.2, 0.316]}, material: rigid}
  - {name: left, shape: box, size: [0.088, 0.016, 0.072], pose: {position: [0.044, 0.2, 0.196]}, material: rigid}
  - {name: middle, shape: box, size: [0.088, 0.016, 0.072], pose: {position: [0.196, 0.2, 0.196]}, material: rigid}
  - {name: right, shape: box, size: [0.088, 0.016, 0.072], pose: {position: [0.356, 0.2, 0.196]}, material: rigid}
  - {name: sill_a, shape: box, size: [0.064, 0.016, 0.008], pose: {position: [0.120, 0.2, 0.164]}, material: rigid}
robot:
  shape: box
  size: [0.08, 0.08, 0.08]
  material: {deformability: 0.5, sensitivity: 1.0}
  core: {shape: box, size: [0.016, 0.016, 0.016], material: rigid}
start: {position: [0.2, 0.064, 0.2]}
goal: {position: [0.2, 0.336, 0.2]}
# used by `pliant bench sampling` to tell which hole a path went through (nearest to the path)
passages:
  - {name: small_hole, position: [0.120, 0.2, 0.200]}
  - {name: large_hole, position: [0.276, 0.2, 0.196]}
planner:
  name: gradient_trrt
  seed: 1
  time_limit: 60
  params: {max_states_failed: 20}
