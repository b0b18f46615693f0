grid: {size: [16, 16, 16], resolution: 0.008, max_memory_mb: 1024}
robot: {shape: box, size: [0.048, 0.048, 0.048], material: rigid}
start: {position: [0.12, 0.04, 0.12]}
goal: {position: [0.12, 0.44, 0.12]}
