# a thin foam wall (20 mm) spanning the whole grid cross-section, held only at the grid boundary; a
# rigid 40 mm cube is pushed straight through it (tearing test). 10 mm voxels, 12 x 16 x 12.
name: sim_thin_wall
grid: {origin: [0, 0, 0], size: [0.12, 0.16, 0.12], resolution: 0.01}
materials:
  foam: {deformability: 0.6, sensitivity: 1.0}
environment:
  - {name: wall, shape: box, size: [0.12, 0.02, 0.12], pose: {position: [0.06, 0.08, 0.06]}, material: foam}
robot:
  shape: box
  size: [0.04, 0.04, 0.04]
  material: rigid
start: {position: [0.06, 0.02, 0.06]}
goal: {position: [0.06, 0.14, 0.06]}
planner: {name: direct}
