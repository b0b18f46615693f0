# a small 3-DOF scene for `pliant pipeline` tests: a thick and a thin foam wall across most of a
# corridor; a rigid 20 mm cube goes through the thick wall, the thin one, or around their free
# side (4 A* path classes). 10 mm voxels, 14 x 16 x 6 voxels; each replay takes well under a second.
name: pipeline_small
grid: {origin: [0, 0, 0], size: [0.14, 0.16, 0.06], resolution: 0.01}
materials:
  foam: {deformability: 0.6, sensitivity: 1.0}
environment:
  - {name: thick, shape: box, size: [0.08, 0.04, 0.06], pose: {position: [0.04, 0.08, 0.03]}, material: foam}
  - {name: thin, shape: box, size: [0.04, 0.01, 0.06], pose: {position: [0.10, 0.085, 0.03]}, material: foam}
robot: {shape: box, size: [0.02, 0.02, 0.02], material: rigid}
start: {position: [0.05, 0.02, 0.03]}
goal: {position: [0.05, 0.14, 0.03]}
planner: {name: astar, params: {p: 0.5, connectivity: 26}}
validation: {speed: 0.1}
variants:
  foam: {}
  softer_foam: {materials: {foam: {deformability: 0.8, sensitivity: 0.5}}}
