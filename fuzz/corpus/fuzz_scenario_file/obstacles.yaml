# A minimum-snap course through a cluttered hall: ten pillars and two rocks in 12 x 8 x 3 m
# (the world of scenarios/waypoints/forest.yaml). planning::plan finds the path, the corridors
# and the minimum-snap trajectory certified to keep the Crazyflie's centre 0.15 m from every
# obstacle; the geometric controller flies it, and the clearance of the vehicle's sphere
# (its 66 mm radius) to every obstacle is measured at every physics step.
format: flatflight-scenario
version: 1
name: obstacles
description: a certified minimum-snap course through ten pillars and two rocks, clearance checked in flight
settings: {duration: 12.0, physics_dt: 0.0005, control_rate: 500, log_rate: 100}
world:
  bounds: {min: [0, 0, 0], max: [12, 8, 3]}
  obstacles:
    - box: {min: [2.0, 3.2, 0], max: [2.4, 3.6, 3]}
    - box: {min: [2.2, 5.5, 0], max: [2.6, 5.9, 3]}
    - box: {min: [3.6, 1.5, 0], max: [4.0, 1.9, 3]}
    - box: {min: [4.0, 4.4, 0], max: [4.4, 4.8, 3]}
    - box: {min: [5.4, 2.8, 0], max: [5.8, 3.2, 3]}
    - box: {min: [5.6, 6.0, 0], max: [6.0, 6.4, 3]}
    - box: {min: [7.0, 4.0, 0], max: [7.4, 4.4, 3]}
    - box: {min: [7.4, 1.2, 0], max: [7.8, 1.6, 3]}
    - box: {min: [8.8, 5.2, 0], max: [9.2, 5.6, 3]}
    - box: {min: [9.0, 2.6, 0], max: [9.4, 3.0, 3]}
    - polytope:
        normals: [[0, 0, -1], [0.6, 0, 0.8], [-1, 0, 0], [0, 1, 0], [0, -1, 0]]
        offsets: [0, 6.8, -6.2, 7.0, -5.0]
    - polytope:
        vertices: [[10.2, 3.6, 0], [11.0, 3.6, 0], [10.6, 4.6, 0], [10.6, 4.0, 1.2]]
vehicles:
  - name: crazyflie
    preset: crazyflie
    start: {position: [0.6, 4.0, 1.0]}
    plan:
      waypoints: [[0.6, 4.0, 1.0], [6.5, 4.5, 1.6], [11.4, 4.0, 1.2]]
      clearance: 0.15
      max_speed: 2.5
      max_acceleration: 3.0
    controller: {type: geometric, feed_forward: true, motor_lag_compensation: true}
    reference: plan
criteria:
  - {vehicle: crazyflie, metric: min_obstacle_clearance, min: 0.05,
     name: "the vehicle's sphere keeps 5 cm from every obstacle"}
  - {vehicle: crazyflie, metric: max_position_error, max: 0.03}
  - {vehicle: crazyflie, metric: recovered, max: 12.0}
