name: broken
grid:
  size: [0.24, 0.48, 0.24]
  resolution: [0.008
robot: {shape: box, size: [0.048, 0.048, 0.048], material: rigid}
