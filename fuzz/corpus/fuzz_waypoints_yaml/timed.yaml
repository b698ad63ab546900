order: jerk
boundary: rest
waypoints:
  - {position: [0, 0, 0], time: 0}
  - {position: [1, 2, 3], time: 1.5, jerk: [0, 0, 0]}
  - {position: [2, 0, 1], time: 3}
