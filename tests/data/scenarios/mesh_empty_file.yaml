grid: {size: [0.24, 0.48, 0.24], resolution: 0.008}
materials:
  foam: {deformability: 0.5, sensitivity: 1.0}
environment:
  - {shape: mesh, mesh: ../meshes/empty.stl, material: foam}
robot: {shape: box, size: [0.048, 0.048, 0.048], material: rigid}
start: {position: [0.12, 0.04, 0.12]}
goal: {position: [0.12, 0.44, 0.12]}
