# calib_tiny: foam_press with a calibration section whose file was made with other validator settings
# (tests/data/calibration/settings_mismatch.yaml, time_step 0.001): planning it is an error naming the
# setting. The calibration's scenario.sha256 is this file's hash without the calibration line.
name: calib_tiny
grid: {origin: [0, 0, 0], size: [0.12, 0.16, 0.12], resolution: 0.01}
materials:
  foam: {deformability: 0.6, sensitivity: 1.0}
environment:
  - {name: backing, shape: box, size: [0.12, 0.02, 0.12], pose: {position: [0.06, 0.15, 0.06]}, material: rigid}
  - {name: foam, shape: box, size: [0.06, 0.03, 0.06], pose: {position: [0.06, 0.125, 0.06]}, material: foam}
robot: {shape: box, size: [0.04, 0.04, 0.04], material: rigid}
start: {position: [0.06, 0.04, 0.06]}
goal: {position: [0.06, 0.10, 0.06]}
planner: {name: direct}
validation: {speed: 0.05}
variants: {soft: {robot: {deformability: 0.5, sensitivity: 2.0}}}
calibration: {file: ../calibration/settings_mismatch.yaml}
