# Broken on purpose: aggressive-tracking with motors six times slower (time constant 0.3 s
# instead of the Hummingbird's 0.05 s). The rotors cannot follow the push's correction, and
# the geometric controller's tracking criteria fail.
format: flatflight-scenario
version: 1
name: aggressive-tracking-slow-motor
description: aggressive-tracking with a 0.3 s motor time constant (expected to fail)
settings: {duration: 5.0, physics_dt: 0.0005, control_rate: 500, log_rate: 200}
disturbances:
  impulses:
    - {time: 2.0, vehicle: geometric, linear: [0.2, 0.0, -0.15]}
vehicles:
  - name: geometric
    preset: hummingbird
    overrides: {motor_time_constant: 0.3}
    start: {on_reference: true}
    controller: {type: geometric, attitude_error: vee, feed_forward: true, motor_lag_compensation: true}
    reference:
      analytic: {kind: circle, radius: 1.4, period: 1.759, centre: [0, 0, 1.5], yaw: heading}
criteria:
  - {vehicle: geometric, metric: rms_position_error, max: 0.05}
  - {vehicle: geometric, metric: max_position_error, max: 0.10}
