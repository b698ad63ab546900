format: flatflight-waypoints
version: 1
order: snap
boundary: {start: rest, end: free}
time_allocation: {max_speed: 2.0, max_acceleration: 3.0}
yaw: {mode: waypoints, order: jerk}
waypoints:
  - position: [0, 0, 1]
    yaw: 0
  - position: [1, 0, 1]
    velocity: [1, ~, 0]
  - [1, 1, 1.5]
  - position: [0, 1, 1]
    acceleration: [0, 0, ~]
    yaw: 1.5
