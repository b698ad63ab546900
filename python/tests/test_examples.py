"""Every example in examples/python runs to the end and writes what it says."""
import os
import subprocess
import sys

import pytest

EXAMPLES = ["plan_waypoints", "fly_window", "basin_study", "crazyflie_export", "scenario_phases"]
OUTPUTS = {"plan_waypoints": "plan_waypoints.png", "fly_window": "fly_window.png",
           "basin_study": "basin_study.png", "crazyflie_export": "figure8.csv",
           "scenario_phases": "scenario_phases.png"}


def test_every_example_is_tested(source_dir):
    found = sorted(p.stem for p in (source_dir / "examples" / "python").glob("*.py"))
    assert found == sorted(EXAMPLES)


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_runs(source_dir, tmp_path, name):
    args = [sys.executable, str(source_dir / "examples" / "python" / f"{name}.py"),
            "--out", str(tmp_path)]
    if name == "basin_study":
        args += ["--trials", "40"]
    subprocess.run(args, check=True, cwd=tmp_path, env=dict(os.environ, MPLBACKEND="Agg"),
                   capture_output=True, text=True, timeout=300)
    assert (tmp_path / OUTPUTS[name]).stat().st_size > 0
