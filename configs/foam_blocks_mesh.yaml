# foam_blocks_mesh: a mesh-driven scenario in the spirit of the paper's PR2 set-up (§IV-B):
# soft foam blocks (OBJ in millimetres) glued to a rigid backing plate (binary STL), a soft
# organ-like blob (OFF) with a sensitivity that rises towards its core, and a cylinder probe robot
# loaded from PLY. 5 mm voxels.
name: foam_blocks_mesh
description: foam blocks on a rigid backing, a sensitive blob, cylinder probe from meshes
grid:
  origin: [0.0, 0.0, 0.0]
  size: [0.30, 0.30, 0.15]        # 60 x 60 x 30 voxels
  resolution: 0.005
  outside: infeasible
materials:
  foam: {deformability: 0.6, sensitivity: 1.0}
environment:
  - name: backing
    shape: mesh
    mesh: ../assets/meshes/backing.stl
    pose: {position: [0.15, 0.29, 0.075]}
    material: rigid
  - name: foam_left
    shape: mesh
    mesh: ../assets/meshes/foam_block_mm.obj
    scale: 0.001
    pose: {position: [0.075, 0.26, 0.075]}
    material: foam
  - name: foam_right
    shape: mesh
    mesh: ../assets/meshes/foam_block_mm.obj
    scale: 0.001
    pose: {position: [0.225, 0.26, 0.075], rpy_deg: [0, 0, 0]}
    material: foam
  - name: blob
    shape: mesh
    mesh: ../assets/meshes/blob.off
    pose: {position: [0.15, 0.15, 0.075], rpy_deg: [0, 0, 30]}
    material: {deformability: 0.8, sensitivity: 2.0}
    sensitivity_profile: {surface: 2.0, core: 10.0, depth: 0.02}
    padding: {distance: 0.01, deformability: 0.9, sensitivity: 0.5}
robot:
  shape: mesh
  mesh: ../assets/meshes/probe.ply
  material: rigid
start: {position: [0.03, 0.15, 0.075]}
goal: {position: [0.27, 0.15, 0.075]}
planner:
  name: direct
  seed: 1
