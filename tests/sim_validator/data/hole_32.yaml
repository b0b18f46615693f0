# a soft 40 mm cube (rigid 20 mm core) pushed through a 32 mm square hole framed by four rigid
# round posts (radius 10 mm) at y = 0.12.
name: sim_hole_32
grid: {origin: [0, 0, 0], size: [0.12, 0.24, 0.12], resolution: 0.01}
environment:
  - {name: left, shape: cylinder, radius: 0.01, height: 0.12, pose: {position: [0.034, 0.12, 0.06]}, material: rigid}
  - {name: right, shape: cylinder, radius: 0.01, height: 0.12, pose: {position: [0.086, 0.12, 0.06]}, material: rigid}
  - {name: bottom, shape: cylinder, radius: 0.01, height: 0.12, pose: {position: [0.06, 0.12, 0.034], rpy_deg: [0, 90, 0]}, material: rigid}
  - {name: top, shape: cylinder, radius: 0.01, height: 0.12, pose: {position: [0.06, 0.12, 0.086], rpy_deg: [0, 90, 0]}, material: rigid}
robot:
  shape: box
  size: [0.04, 0.04, 0.04]
  material: {deformability: 0.5, sensitivity: 1.0}
  core: {shape: box, size: [0.02, 0.02, 0.02], material: rigid}
start: {position: [0.06, 0.04, 0.06]}
goal: {position: [0.06, 0.20, 0.06]}
planner: {name: direct}
validation: {speed: 0.1}
