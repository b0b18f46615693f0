# foam_press: the plan-then-validate example of tools/demo. A foam block (60 x 30 x 60 mm, 648
# tets in the validator) glued to a rigid backing; a rigid 40 mm cube presses 10 mm into it
# along +y. Variants: hard robot (default) and a soft robot with a rigid 20 mm core.
name: foam_press
grid: {origin: [0, 0, 0], size: [0.12, 0.16, 0.12], resolution: 0.01}
materials:
  foam: {deformability: 0.6, sensitivity: 1.0}
environment:
  - {name: backing, shape: box, size: [0.12, 0.02, 0.12], pose: {position: [0.06, 0.15, 0.06]}, material: rigid}
  - {name: foam, shape: box, size: [0.06, 0.03, 0.06], pose: {position: [0.06, 0.125, 0.06]}, material: foam}
robot:
  shape: box
  size: [0.04, 0.04, 0.04]
  material: rigid
  core: {shape: box, size: [0.02, 0.02, 0.02], material: rigid}
start: {position: [0.06, 0.04, 0.06]}
goal: {position: [0.06, 0.10, 0.06]}   # presses 10 mm into the foam
planner: {name: direct}
validation: {speed: 0.05}
variants:
  hard_robot_soft_env: {}
  soft_robot_soft_env: {robot: {deformability: 0.5, sensitivity: 2.0}}
