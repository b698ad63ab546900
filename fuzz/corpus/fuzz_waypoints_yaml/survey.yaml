# A survey path without times: durations from a trapezoidal speed profile (1.5 m/s, 2 m/s^2),
# yaw facing the direction of travel.
order: snap
time_allocation:
  max_speed: 1.5
  max_acceleration: 2.0
yaw:
  mode: face_travel
waypoints:
  - [0.0, 0.0, 1.0]
  - [3.0, 0.0, 1.0]
  - [3.0, 1.0, 1.5]
  - [0.0, 1.0, 1.5]
  - [0.0, 2.0, 2.0]
  - [3.0, 2.0, 2.0]
