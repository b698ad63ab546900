"""Export a trajectory for a Crazyflie (Crazyswarm's piecewise-polynomial CSV: degree 7, at
most 31 pieces in the firmware's memory) and read it back.

    python3 examples/python/crazyflie_export.py [--out DIR]

Writes DIR/figure8.csv, loadable by Crazyswarm's uav_trajectory.Trajectory.loadcsv, and
checks that reading it back gives the same positions.
"""
import argparse
import pathlib

import numpy as np

import flatflight as ff


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."))
    out = parser.parse_args().out
    out.mkdir(parents=True, exist_ok=True)

    # A figure eight through 9 waypoints, 0.8 s apart, minimum snap (degree 7).
    s = np.linspace(0, 2 * np.pi, 9)
    waypoints = np.stack([np.sin(s), 0.5 * np.sin(2 * s), np.full_like(s, 1.0)], axis=1)
    traj, _ = ff.plan(waypoints, [0.8] * 8, "snap")
    vehicle = ff.vehicle("crazyflie")
    print(f"feasible: {ff.check_feasibility(vehicle, traj).feasible}, "
          f"{traj.piece_count} pieces (a Crazyflie holds {ff.CRAZYFLIE_MAX_PIECES})")

    path = out / "figure8.csv"
    warnings = ff.write_crazyflie_csv(path, traj)
    for w in warnings:
        print("warning:", w)
    back = ff.read_crazyflie_csv(path)  # 4-D: x, y, z and a zero yaw
    t = np.linspace(0, traj.total_duration, 200)
    error = np.abs(back.evaluate(t)[:, :3] - traj.evaluate(t)).max()
    print(f"wrote {path}; read back: {back.piece_count} pieces, max position difference "
          f"{error:.3g} m")
    if error > 1e-12:
        raise SystemExit("the file read back differs from the trajectory")


if __name__ == "__main__":
    main()
