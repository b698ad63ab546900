# The rolled window of window.yaml, planned instead of written by hand: the file gives the
# opening, the planner chooses the roll, the passage speed, the approach and the recovery,
# and certifies the vehicle's box clear of the frame.
#   flatflight plan scenarios/waypoints/window-planned.yaml --vehicle crazyflie --out window/trajectory.json
format: flatflight-waypoints
version: 1
bounds: {min: [-1, -2, 0], max: [5, 2, 3]}
window:
  centre: [2.0, 0.0, 1.5]
  normal: [1, 0, 0]                          # flown through along +x
  long_axis: [0, 0.70710678118654752, 0.70710678118654752]   # the slot leans 45 degrees
  long_side: 0.30                            # m, inner
  short_side: 0.08                           # m, inner: the Crazyflie is 29 mm high
  thickness: 0.02
  frame_width: 0.03
  after_waypoint: 0                          # between waypoints[0] and waypoints[1]
waypoints:
  - position: [0.0, 0.0, 1.0]
  - position: [4.0, 0.0, 1.0]
