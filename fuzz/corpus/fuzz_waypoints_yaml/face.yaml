order: acc
yaw: {mode: face_travel}
waypoints: [[0, 0, 1], [2, 0, 1], [2, 2, 1]]
