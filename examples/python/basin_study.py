"""A Monte Carlo basin study of the geometric controller: trials from hover with random
initial attitudes and body rates, and the fraction that converges against the initial
attitude error, beside the fraction the basin inequalities of [Lee10] guarantee.

    python3 examples/python/basin_study.py [--out DIR] [--trials N]

Writes DIR/basin_study.png.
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
    parser.add_argument("--trials", type=int, default=200)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    vehicle = ff.vehicle("crazyflie")
    options = ff.MonteCarloOptions()
    options.trials = args.trials
    options.seed = 1
    outcomes = ff.run_trials(vehicle, ff.GeometricController(vehicle), options)
    d = outcomes.to_dict()
    print(outcomes, outcomes.counts())

    edges = np.linspace(0, np.pi, 10)
    centre = 0.5 * (edges[1:] + edges[:-1])
    which = np.clip(np.digitize(d["angle"], edges) - 1, 0, len(centre) - 1)
    converged = [d["converged"][which == b].mean() if np.any(which == b) else np.nan
                 for b in range(len(centre))]
    guaranteed = [d["tracking_guaranteed"][which == b].mean() if np.any(which == b) else np.nan
                  for b in range(len(centre))]

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(centre, converged, "o-", label="converged (simulation)")
    ax.plot(centre, guaranteed, "s--", label="guaranteed (basin inequality)")
    ax.set(xlabel="initial attitude error (rad)", ylabel="fraction", ylim=(-0.05, 1.05),
           title=f"Geometric controller, {args.trials} trials")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out / "basin_study.png", dpi=80)
    print(f"wrote {args.out / 'basin_study.png'}")


if __name__ == "__main__":
    main()
