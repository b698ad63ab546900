bounds: {min: [0, 0, 0], max: [4, 2, 2]}
obstacles:
  - box: {min: [1.5, 0, 0], max: [2, 1.2, 2]}
  - polytope: {vertices: [[3, 1, 0], [3.5, 1, 0], [3, 1.5, 0], [3, 1, 0.5]]}
clearance: 0.1
waypoints:
  - [0.5, 0.5, 1]
  - {position: [2.5, 1.5, 1], thrust_direction: [0, -0.2, 1], thrust: 0.3}
  - [3.5, 0.5, 1]
