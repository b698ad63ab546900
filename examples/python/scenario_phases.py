"""Fly the bundled window scenario (scenarios/window-sequenced.yaml: geometric control on the
approach, the attitude controller rolled through the window, levelling, hover recovery) and
plot its phases and attitude.

    python3 examples/python/scenario_phases.py [--out DIR]

Writes DIR/scenario_phases.png (roll, pitch, yaw and the position error, each phase shaded)
and DIR/run/, the run folder `flatflight run` writes (less report.html); prints each criterion.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import flatflight as ff  # noqa: E402

SCENARIO = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "window-sequenced.yaml"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."))
    out = parser.parse_args().out
    out.mkdir(parents=True, exist_ok=True)

    run = ff.run_scenario(SCENARIO, out / "run")
    for c in run.summary["criteria"]:
        print(f"[{'pass' if c['passed'] else 'FAIL'}] {c['name']}: {c['value']:.4g} {c['unit']}")
    name = run.vehicles[0]
    log = run.columns[name]
    phases = run.summary["vehicles"][0]["phases"]
    euler = ff.euler_zxy_from_rotation(log["R_WB"])

    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8, 7))
    series = [(euler[:, 0], "roll (rad)"), (euler[:, 1], "pitch (rad)"),
              (euler[:, 2], "yaw (rad)"), (log["position_error"], "position error (m)")]
    for ax, (values, label) in zip(axes, series):
        for k, p in enumerate(phases):
            ax.axvspan(p["start"], p["end"], color=f"C{k}", alpha=0.12,
                       label=p["name"] if ax is axes[0] else None)
        ax.plot(log["t"], values, color="k", lw=1)
        ax.set_ylabel(label)
    axes[0].legend(loc="upper right", fontsize=7, ncol=len(phases))
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{run.name}: {'passed' if run.passed else 'failed: ' + run.failure}")
    fig.tight_layout()
    fig.savefig(out / "scenario_phases.png", dpi=80)
    print(f"wrote {out / 'scenario_phases.png'} and {out / 'run'}")


if __name__ == "__main__":
    main()
