# gust-rejection with the gust 12 m/s and held (MIL-F-8785C's discrete gust): the drag it
# exerts, (0.01 + 0.005 x 12) x 12 = 0.84 N, is beyond the 0.49 N of horizontal force the
# Crazyflie's rotors can give while holding its weight (thrust-to-weight 1.95:
# m g sqrt(1.95^2 - 1) = 0.49 N), so the vehicle is blown away.
format: flatflight-scenario
version: 1
name: gust-rejection-beyond-thrust
description: a 12 m/s held gust, beyond what the Crazyflie's thrust can hold against
settings: {duration: 6.0, physics_dt: 0.0005, control_rate: 500, log_rate: 500}
disturbances:
  wind:
    velocity: [1.5, 0.0, 0.0]
    gusts:
      - {start: 3.0, duration: 1.0, peak: [0.0, 12.0, 0.0], hold: true}
vehicles:
  - name: crazyflie
    preset: crazyflie
    drag: {linear: 0.01, quadratic: 0.005}
    start: {position: [0.0, 0.0, 1.0]}
    recovery: {position: 0.07, speed: 0.05, tilt_deg: 8}
    controller: {type: geometric}
    reference: {hover: {position: [0.0, 0.0, 1.0]}}
criteria:
  - {vehicle: crazyflie, metric: max_position_error, max: 0.15,
     name: "within 15 cm of the point through the wind and the gust"}
  - {vehicle: crazyflie, metric: recovered, max: 5.5}
