# free space: a soft 40 mm cube (4x4x4 voxels = 384 tets) with a rigid 20 mm core, nothing to touch.
name: sim_free_space
grid: {origin: [0, 0, 0], size: [0.12, 0.24, 0.12], resolution: 0.01}
robot:
  shape: box
  size: [0.04, 0.04, 0.04]
  material: {deformability: 0.5, sensitivity: 1.0}
  core: {shape: box, size: [0.02, 0.02, 0.02], material: rigid}
start: {position: [0.06, 0.04, 0.06]}
goal: {position: [0.06, 0.20, 0.06]}
planner: {name: direct}
validation: {speed: 0.1}
