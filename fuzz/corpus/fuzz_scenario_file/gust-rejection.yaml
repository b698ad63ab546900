# A Crazyflie holding a point in a 1.5 m/s mean wind along x, struck at t = 3 s by a 1-cosine
# crosswind gust of 3 m/s peak along y lasting 1 s (CS-25.341's shape). The preset carries no
# drag, so the vehicle is given isotropic drag, F = -(0.01 + 0.005 |v_a|) v_a N on the air-
# relative velocity (sim/environment.hpp). The geometric controller has no integral term: in
# the mean wind it holds the point F / (m K_p) = 0.02625 / (0.03 x 16) = 54.7 mm downwind,
# tilted atan(F / (m g)) = 5.1 degrees into the wind; the gust pushes it aside and it returns.
format: flatflight-scenario
version: 1
name: gust-rejection
description: a hovering Crazyflie in a 1.5 m/s wind, hit by a 3 m/s crosswind gust
settings: {duration: 6.0, physics_dt: 0.0005, control_rate: 500, log_rate: 500}
disturbances:
  wind:
    velocity: [1.5, 0.0, 0.0]
    gusts:
      - {start: 3.0, duration: 1.0, peak: [0.0, 3.0, 0.0]}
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
  - {vehicle: crazyflie, metric: max_tilt, max_deg: 20}
  - {vehicle: crazyflie, metric: saturation_time, max: 0.0, name: "no rotor saturates"}
  - {vehicle: crazyflie, metric: recovered, max: 5.5,
     name: "back at the windy hover point (7 cm, 5 cm/s, 8 degrees) by 5.5 s"}
