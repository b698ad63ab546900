# An obstacle course: a forest of pillars and two rocks in a 12 x 8 x 3 m hall, flown from
# one end to the other. The planner finds the path, the minimum-snap trajectory certified
# clear of every obstacle by `clearance`, and the times.
#   flatflight plan scenarios/waypoints/forest.yaml --vehicle crazyflie --out forest/trajectory.json
format: flatflight-waypoints
version: 1
bounds: {min: [0, 0, 0], max: [12, 8, 3]}
clearance: 0.15                     # m between the vehicle's centre and any obstacle
time_allocation: {max_speed: 2.5, max_acceleration: 3.0}
obstacles:
  - box: {min: [2.0, 3.2, 0], max: [2.4, 3.6, 3]}     # pillars, floor to ceiling
  - box: {min: [2.2, 5.5, 0], max: [2.6, 5.9, 3]}
  - box: {min: [3.6, 1.5, 0], max: [4.0, 1.9, 3]}
  - box: {min: [4.0, 4.4, 0], max: [4.4, 4.8, 3]}
  - box: {min: [5.4, 2.8, 0], max: [5.8, 3.2, 3]}
  - box: {min: [5.6, 6.0, 0], max: [6.0, 6.4, 3]}
  - box: {min: [7.0, 4.0, 0], max: [7.4, 4.4, 3]}
  - box: {min: [7.4, 1.2, 0], max: [7.8, 1.6, 3]}
  - box: {min: [8.8, 5.2, 0], max: [9.2, 5.6, 3]}
  - box: {min: [9.0, 2.6, 0], max: [9.4, 3.0, 3]}
  - polytope:                       # a rock: a slanted slab, n . x <= d
      normals: [[0, 0, -1], [0.6, 0, 0.8], [-1, 0, 0], [0, 1, 0], [0, -1, 0]]
      offsets: [0, 6.8, -6.2, 7.0, -5.0]
  - polytope:                       # a boulder, as its corners
      vertices: [[10.2, 3.6, 0], [11.0, 3.6, 0], [10.6, 4.6, 0], [10.6, 4.0, 1.2]]
waypoints:
  - position: [0.6, 4.0, 1.0]
  - position: [6.5, 4.5, 1.6]
  - position: [11.4, 4.0, 1.2]
