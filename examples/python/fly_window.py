"""Plan through a narrow window (a slot rolled 45 degrees), fly it in the simulator under
the geometric controller, and plot the attitude.

    python3 examples/python/fly_window.py [--out DIR]

Writes DIR/fly_window.png: roll, pitch and yaw (Z-X-Y Euler angles, rad) of the reference
and of the flown vehicle, with the window's crossing marked.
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

    # The hummingbird: the crazyflie's window trajectory needs 99% of its top rotor speed,
    # leaving the feedback nothing to correct with.
    vehicle = ff.vehicle("hummingbird")
    # The slot's short side is 4 cm more than the body's height: passable only rolled.
    slot = vehicle.params.body_height + 0.04
    plan = ff.plan_in_world(ff.slot_window_problem(short_side=slot), vehicle)
    passage = plan.window
    print(f"{plan}: passage at {passage['speed']:.2f} m/s, roll {passage['roll']:.3f} rad, "
          f"box clearance >= {plan.window_clearance['lower'] * 1000:.1f} mm")

    flight = ff.fly(vehicle, plan.trajectory)
    log = flight.log.to_dict()
    flown = ff.euler_zxy_from_rotation(log["R_WB"])
    reference = ff.flat_state(vehicle, plan.trajectory, np.clip(log["t"], 0,
                                                                plan.trajectory.total_duration))
    print(f"rms position error {flight.metrics.rms_position_error * 1000:.1f} mm, "
          f"max tilt {flight.metrics.max_tilt:.3f} rad, diverged: {flight.diverged}")

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 6))
    for k, (ax, name) in enumerate(zip(axes, ("roll", "pitch", "yaw"))):
        ax.plot(log["t"], reference["euler_zxy"][:, k], "--", label="reference")
        ax.plot(log["t"], flown[:, k], label="flown")
        ax.axvline(plan.window_time, color="grey", lw=0.8)
        ax.set_ylabel(f"{name} (rad)")
    axes[0].legend()
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Through the window: attitude")
    fig.tight_layout()
    fig.savefig(out / "fly_window.png", dpi=80)
    print(f"wrote {out / 'fly_window.png'}")


if __name__ == "__main__":
    main()
