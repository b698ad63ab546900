# The narrow window flown as one planned trajectory: planning::plan designs the passage (a
# constant-attitude parabola through the frame, rolled so the airframe's box fits) and a
# minimum-snap trajectory to and from it; the geometric controller with the flatness
# feed-forward tracks it all the way. The window's short side, 6 cm, is 3.1 cm more than
# the Crazyflie's 2.9 cm height. The airframe's oriented box is checked against the frame's
# bars at every physics step. window-sequenced flies the same window with three controllers.
format: flatflight-scenario
version: 1
name: window-tracked
description: a window 3.1 cm taller than the Crazyflie, threaded by one planned trajectory under the geometric controller
settings: {duration: 9.0, physics_dt: 0.0005, control_rate: 500, log_rate: 500}
world:
  windows:
    gate:
      centre: [2.0, 0.0, 1.5]
      normal: [1.0, 0.0, 0.0]
      long_axis: [0.0, 0.70710678118654752, 0.70710678118654752]
      long_side: 0.75
      short_side: 0.115
      thickness: 0.02
      frame_width: 0.05
vehicles:
  - name: plus
    preset: plus
    start: {position: [0.0, 0.0, 1.5]}
    plan:
      waypoints: [[0.0, 0.0, 1.5], [4.0, 0.0, 1.5]]
      window: gate
      max_acceleration: 2.0
    controller: {type: geometric, feed_forward: true, motor_lag_compensation: true}
    reference: plan
criteria:
  - {vehicle: plus, metric: min_window_clearance, min: 0.005,
     name: "the airframe's box keeps 5 mm from the frame"}
  - {vehicle: plus, metric: max_position_error, max: 0.02}
  - {vehicle: plus, metric: recovered, max: 8.0}
