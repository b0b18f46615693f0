grid:
  size: [0.24, 0.48, 0.24]
  resolution: 0.008
  resolution: 0.004
robot: {shape: box, size: [0.048, 0.048, 0.048], material: rigid}
start: {position: [0.12, 0.04, 0.12]}
goal: {position: [0.12, 0.44, 0.12]}
