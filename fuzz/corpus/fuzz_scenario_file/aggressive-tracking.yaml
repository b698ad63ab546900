# Flight far from hover: a 1.4 m circle at 5 m/s (centripetal acceleration 17.9 m/s^2, so the
# thrust axis tilts 61 degrees from vertical), flown by two Hummingbirds on the same reference
# side by side: one under the geometric controller on SE(3) with the flatness feed-forward
# [Lee10, MK11], one under the linearised hover controller (the Nonlinear Control lecture's
# baseline, small-angle laws). The geometric controller passes its tracking criteria; the
# hover controller is shown failing: its errors are stated as ratios to the geometric ones.
format: flatflight-scenario
version: 1
name: aggressive-tracking
description: geometric SE(3) control against the linearised hover controller at 5 m/s and 61 degrees of tilt
settings: {duration: 5.0, physics_dt: 0.0005, control_rate: 500, log_rate: 200}
world:
  ground: {height: 0.0}
disturbances:
  impulses:   # the same push on both at t = 2 s: 0.25 N s outwards and down (0.5 m/s on 0.5 kg)
    - {time: 2.0, vehicle: geometric, linear: [0.2, 0.0, -0.15]}
    - {time: 2.0, vehicle: hover, linear: [0.2, 0.0, -0.15]}
vehicles:
  - name: geometric
    preset: hummingbird
    start: {on_reference: true}
    controller: {type: geometric, attitude_error: vee, feed_forward: true, motor_lag_compensation: true}
    reference:
      analytic: {kind: circle, radius: 1.4, period: 1.759, centre: [0, 0, 1.5], yaw: heading}
  - name: hover
    preset: hummingbird
    start: {on_reference: true}
    controller: {type: hover, motor_lag_compensation: true}
    reference:
      analytic: {kind: circle, radius: 1.4, period: 1.759, centre: [0, 4, 1.5], yaw: heading}
criteria:
  - {vehicle: geometric, metric: max_speed, min: 4.8}
  - {vehicle: geometric, metric: max_tilt, min_deg: 60}
  - {vehicle: geometric, metric: rms_position_error, max: 0.05}
  - {vehicle: geometric, metric: max_position_error, max: 0.10}
  - {vehicle: geometric, metric: max_tilt, max_deg: 70}
  - {vehicle: hover, metric: rms_position_error, ratio_to: geometric, min: 5,
     name: "the hover controller's RMS error is at least 5 x the geometric one's"}
