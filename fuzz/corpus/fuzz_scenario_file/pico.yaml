# The pico preset (11 cm tip to tip, 20 g: the Crazyflie scaled down, docs/vehicles.md) at its
# 6 m/s top speed: a 3 m circle in 3.14 s (12 m/s^2 centripetal, 51 degrees of tilt), beside
# a Crazyflie and a Hummingbird on the same circle. At t = 2 s each is kicked by 8 rad/s about
# its x axis (an angular impulse of J_xx x 8 rad/s). The J-scaled gains give all three the same
# tracking basin of [Lee10] (control/basin.hpp: the bound does not depend on J), and all three
# stay inside it; what differs is the rotors' moment relative to the inertia, which grows as
# the vehicle shrinks (Froude scaling: angular accelerations like 1/s), so the pico saturates
# least and departs least from the circle.
format: flatflight-scenario
version: 1
name: pico
description: the 20 g pico at 6 m/s, kicked by 8 rad/s beside a Crazyflie and a Hummingbird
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
    reference: {analytic: {kind: circle, radius: 3.0, period: 3.14159265, centre: [0, 0, 1.5], yaw: heading}}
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
