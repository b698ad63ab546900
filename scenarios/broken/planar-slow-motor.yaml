# Broken on purpose: the planar course (scenarios/planar.yaml) with motors three times slower
# (time constant 0.15 s instead of the Hummingbird's 0.05 s). The plan does not depend on the
# motors; the rotors lag the 63 degree turns, the attitude loop falls behind, saturates the
# rotors and tumbles: the tracking and saturation criteria fail.
format: flatflight-scenario
version: 1
name: planar-slow-motor
description: the planar course with a 0.15 s motor time constant (expected to fail)
settings: {duration: 6.0, physics_dt: 0.0005, control_rate: 500, log_rate: 200}
world:
  ground: false
vehicles:
  - name: geometric
    model: planar
    preset: hummingbird
    overrides: {motor_time_constant: 0.15}
    start: {position: [0, 0, 1.5]}
    plan:
      waypoints: [[0, 0, 1.5], [0, 2.5, 2.5], [0, 0, 3.5], [0, -2.5, 2.5], [0, 0, 1.5]]
      max_speed: 5.0
      max_acceleration: 10.0
    controller: {type: geometric, feed_forward: true}
    reference: plan
criteria:
  - {vehicle: geometric, metric: rms_position_error, max: 0.04}
  - {vehicle: geometric, metric: max_position_error, max: 0.08}
  - {vehicle: geometric, metric: saturation_time, max: 0.0}
