# Broken on purpose: window-tracked with a window only 2.5 mm taller than the vehicle (87.5 mm
# for 85 mm), planned with a 1 mm gap: the flown box comes within less than the 5 mm the
# criterion asks (it touches the frame), and the run fails.
format: flatflight-scenario
version: 1
name: window-tracked-narrow
description: window-tracked through a window 2.5 mm taller than the vehicle (expected to fail)
settings: {duration: 9.0, physics_dt: 0.0005, control_rate: 500, log_rate: 500}
world:
  windows:
    gate:
      centre: [2.0, 0.0, 1.5]
      normal: [1.0, 0.0, 0.0]
      long_axis: [0.0, 0.70710678118654752, 0.70710678118654752]
      long_side: 0.75
      short_side: 0.0875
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
      window_gap: 0.001
    controller: {type: geometric, feed_forward: true, motor_lag_compensation: true}
    reference: plan
criteria:
  - {vehicle: plus, metric: min_window_clearance, min: 0.005,
     name: "the airframe's box keeps 5 mm from the frame"}
  - {vehicle: plus, metric: max_position_error, max: 0.02}
  - {vehicle: plus, metric: recovered, max: 8.0}
