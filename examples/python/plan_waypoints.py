"""Plan a minimum-snap trajectory through waypoints and plot it (matplotlib).

    python3 examples/python/plan_waypoints.py [--out DIR]

Writes DIR/plan_waypoints.png: the path seen from above and the speed against time.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import flatflight as ff  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."))
    out = parser.parse_args().out
    out.mkdir(parents=True, exist_ok=True)

    # Waypoints (m, world frame, z up), durations from a trapezoidal speed profile.
    waypoints = ff.waypoint_file(
        np.array([[0, 0, 1], [2, 0, 1.5], [2, 2, 1], [0, 2, 1.5], [0, 0, 1]], float),
        order="snap", max_speed=1.5, max_acceleration=2.0)
    planned = ff.plan_waypoints(waypoints)
    traj = planned.trajectory
    vehicle = ff.vehicle("crazyflie")
    report = ff.check_feasibility(vehicle, traj)
    print(f"{traj.piece_count} pieces, {traj.total_duration:.2f} s, cost {planned.cost:.4g}, "
          f"feasible for the crazyflie: {report.feasible}")

    t = np.linspace(0, traj.total_duration, 500)
    p = traj.evaluate(t)
    speed = np.linalg.norm(traj.evaluate(t, 1)[:, :3], axis=1)
    thrust = ff.flat_state(vehicle, traj, t)["thrust"]  # one batch call, N

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(p[:, 0], p[:, 1])
    ax1.plot(waypoints.positions[:, 0], waypoints.positions[:, 1], "o")
    ax1.set(xlabel="x (m)", ylabel="y (m)", title="path", aspect="equal")
    ax2.plot(t, speed, label="speed (m/s)")
    ax2.plot(t, thrust / (vehicle.mass * 9.81), label="thrust / weight")
    ax2.set(xlabel="t (s)", title="speed and thrust")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(out / "plan_waypoints.png", dpi=80)
    print(f"wrote {out / 'plan_waypoints.png'}")


if __name__ == "__main__":
    main()
