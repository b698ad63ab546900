# Broken on purpose: the pico on a 1.5 m circle at 6 m/s (24 m/s^2 centripetal: a thrust of
# 2.6 m g, beyond the pico's 1.95 m g), so it cannot hold the circle.
format: flatflight-scenario
version: 1
name: pico-beyond-thrust
description: the pico asked for 2.6 m g of thrust (expected to fail)
settings: {duration: 4.0, physics_dt: 0.0005, control_rate: 500, log_rate: 500}
disturbances:
  impulses:
    - {time: 2.0, vehicle: pico, angular: [6.13704e-05, 0, 0]}
    - {time: 2.0, vehicle: crazyflie, angular: [0.00013256, 0, 0]}
    - {time: 2.0, vehicle: hummingbird, angular: [0.01856, 0, 0]}
vehicles:
  - name: pico
    preset: pico
    start: {on_reference: true}
    controller: {type: geometric, motor_lag_compensation: true}
    reference: {analytic: {kind: circle, radius: 1.5, period: 1.5707963, centre: [0, 0, 1.5], yaw: heading}}
  - name: crazyflie
    preset: crazyflie
    start: {on_reference: true}
    controller: {type: geometric, motor_lag_compensation: true}
    reference: {analytic: {kind: circle, radius: 3.0, period: 3.14159265, centre: [0, 8, 1.5], yaw: heading}}
  - name: hummingbird
    preset: hummingbird
    start: {on_reference: true}
    controller: {type: geometric, motor_lag_compensation: true}
    reference: {analytic: {kind: circle, radius: 3.0, period: 3.14159265, centre: [0, 16, 1.5], yaw: heading}}
criteria:
  - {vehicle: pico, metric: max_speed, min: 5.9}
  - {vehicle: pico, metric: max_position_error, max: 0.15}
  - {vehicle: pico, metric: basin_guaranteed_fraction, min: 1.0,
     name: "the pico stays inside the tracking basin at every sample"}
  - {vehicle: pico, metric: max_position_error, ratio_to: crazyflie, max: 0.5,
     name: "the pico departs at most half as far as the Crazyflie"}
  - {vehicle: pico, metric: max_position_error, ratio_to: hummingbird, max: 0.8,
     name: "the pico departs less than the Hummingbird"}
