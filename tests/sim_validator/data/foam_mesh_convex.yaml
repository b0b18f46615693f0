# foam.yaml with the rigid backing loaded from a convex mesh (assets/meshes/backing.stl, a 300 x 20 x 120 mm plate: Bullet convex hull).
name: sim_foam_mesh_convex
grid: {origin: [0, 0, 0], size: [0.30, 0.16, 0.12], resolution: 0.01}
materials:
  foam: {deformability: 0.6, sensitivity: 1.0}
environment:
  - {name: backing, shape: mesh, mesh: ../../../assets/meshes/backing.stl, pose: {position: [0.06, 0.15, 0.06]}, material: rigid}
  - {name: foam, shape: box, size: [0.06, 0.03, 0.06], pose: {position: [0.06, 0.125, 0.06]}, material: foam}
robot:
  shape: box
  size: [0.04, 0.04, 0.04]
  material: rigid
start: {position: [0.06, 0.04, 0.06]}
goal: {position: [0.06, 0.10, 0.06]}
planner: {name: direct}
validation: {speed: 0.05}
