# Threading a window rolled 45 degrees: at the window the thrust direction a + g e3 must be
# the window's normal-in-plane direction (0, -sin 45, cos 45), so the acceleration there is
# fixed to (0, -g tan 45, 0) with zero vertical acceleration, flying through along +x.
format: flatflight-waypoints
version: 1
order: snap
boundary: rest            # v = a = j = 0 at both ends
waypoints:
  - position: [0.0, 0.0, 1.0]
    time: 0.0
  - position: [1.0, 0.4, 1.2]
    time: 1.2
  - position: [2.0, 0.0, 1.5]        # the window's centre
    time: 2.0
    velocity: [2.0, ~, 0.0]          # through it along +x; y velocity left free
    acceleration: [0.0, -9.81, 0.0]  # rolled 45 degrees
  - position: [3.0, -0.4, 1.3]
    time: 2.8
  - position: [4.0, 0.0, 1.0]
    time: 4.2
