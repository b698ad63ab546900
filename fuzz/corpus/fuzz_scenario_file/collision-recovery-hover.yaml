# collision-recovery with the lecture's linearised hover controller in the recovery phase:
# the kick (tilt past 40 degrees, 24 rad/s) is far outside the region where its small-angle
# model holds, and the vehicle is lost. Fails its recovery criteria.
format: flatflight-scenario
version: 1
name: collision-recovery-hover
description: "the same collision, recovered by the linearised hover controller: it is lost"
settings: {duration: 4.0, physics_dt: 0.0005, control_rate: 500, log_rate: 500}
contact: {restitution: 0.5, friction: 0.3}
vehicles:
  - name: a
    preset: crazyflie
    start: {position: [-0.2, -0.01, 0.995], velocity: [1.0, 0.0, 0.0]}
    recovery: {position: 0.02, speed: 0.05, tilt_deg: 2}
    phases:
      - name: coast
        controller: {type: attitude}
        target: {attitude: {roll_deg: 0, pitch_deg: 0, yaw_deg: 0}}
        until: {time: 0.154}
      - name: recover
        controller: {type: hover}
        target: {hover: {position: [-0.15, -0.01, 1.0]}}
  - name: b
    preset: crazyflie
    start: {position: [0.2, 0.01, 1.005], velocity: [-1.0, 0.0, 0.0], attitude: {yaw_deg: 45}}
    recovery: {position: 0.02, speed: 0.05, tilt_deg: 2}
    phases:
      - name: coast
        controller: {type: attitude}
        target: {attitude: {roll_deg: 0, pitch_deg: 0, yaw_deg: 45}}
        until: {time: 0.154}
      - name: recover
        controller: {type: hover}
        target: {hover: {position: [0.15, 0.01, 1.0], yaw_deg: 45}}
criteria:
  - {vehicle: a, metric: max_tilt, min_deg: 20, name: "a is knocked over 20 degrees (the collision happened)"}
  - {vehicle: b, metric: max_tilt, min_deg: 20, name: "b is knocked over 20 degrees (the collision happened)"}
  - {vehicle: a, metric: recovered, max: 3.5, name: "a back in hover (2 cm, 5 cm/s, 2 degrees) by 3.5 s"}
  - {vehicle: b, metric: recovered, max: 3.5, name: "b back in hover (2 cm, 5 cm/s, 2 degrees) by 3.5 s"}
  - {vehicle: a, metric: final_position_error, max: 0.005}
  - {vehicle: b, metric: final_position_error, max: 0.005}
