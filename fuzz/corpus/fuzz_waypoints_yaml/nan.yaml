waypoints:
  - [0, 0, nan]
  - [1, 0, 1]
