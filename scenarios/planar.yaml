# The planar (y-z) quadrotor (docs/math.md) on an aggressive minimum-snap course in its plane:
# a Hummingbird reduced to the plane (two rotors at +-L along b2 with the preset's thrust
# range, arm and 50 ms motor lag: docs/vehicles.md) flown by the planar restriction of the
# geometric controller [Lee10] with the planar flatness feed-forward, and by the linearised
# hover controller on the same course, side by side (docs/control.md, "Planar controllers").
format: flatflight-scenario
version: 1
name: planar
description: the planar quadrotor on a minimum-snap y-z course, geometric against linearised hover control
settings: {duration: 6.0, physics_dt: 0.0005, control_rate: 500, log_rate: 200}
world:
  ground: false
vehicles:
  - name: geometric
    model: planar
    preset: hummingbird
    start: {position: [0, 0, 1.5]}
    plan:
      waypoints: [[0, 0, 1.5], [0, 2.5, 2.5], [0, 0, 3.5], [0, -2.5, 2.5], [0, 0, 1.5]]
      max_speed: 5.0
      max_acceleration: 10.0
    controller: {type: geometric, feed_forward: true}
    reference: plan
  - name: hover
    model: planar
    preset: hummingbird
    start: {position: [0, 0, 1.5]}
    plan:
      waypoints: [[0, 0, 1.5], [0, 2.5, 2.5], [0, 0, 3.5], [0, -2.5, 2.5], [0, 0, 1.5]]
      max_speed: 5.0
      max_acceleration: 10.0
    controller: {type: hover}
    reference: plan
criteria:
  - {vehicle: geometric, metric: max_speed, min: 7.0}
  - {vehicle: geometric, metric: max_tilt, min_deg: 60}
  - {vehicle: geometric, metric: rms_position_error, max: 0.04}
  - {vehicle: geometric, metric: max_position_error, max: 0.08}
  - {vehicle: geometric, metric: saturation_time, max: 0.0}
  - {vehicle: hover, metric: rms_position_error, ratio_to: geometric, min: 100,
     name: "the hover controller's RMS error is at least 100 x the geometric one's"}
