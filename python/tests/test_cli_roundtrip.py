"""Python and the CLI give the same files for the same inputs, byte for byte: a JSON and a
Crazyflie CSV written from Python are read back bit-identically by the CLI, and the reverse;
a flight flown from Python writes the CLI's trajectory.json, log.csv and summary.json."""
import subprocess

import numpy as np
import pytest

import flatflight as ff


def run(cli, *args):
    subprocess.run([cli, *map(str, args)], check=True, capture_output=True, text=True)


@pytest.fixture
def survey(source_dir):
    return source_dir / "scenarios" / "waypoints" / "survey.yaml"


@pytest.mark.parametrize("suffix,fmt", [("json", "json"), ("csv", "crazyflie")])
def test_cli_plan_equals_python_plan(cli, survey, tmp_path, suffix, fmt):
    cli_file = tmp_path / f"cli.{suffix}"
    run(cli, "plan", survey, "--out", cli_file, "--format", fmt)
    planned = ff.plan_waypoints(ff.read_waypoints(survey))
    py_file = tmp_path / f"py.{suffix}"
    ff.write_trajectory(py_file, planned.trajectory, format=fmt)
    assert py_file.read_bytes() == cli_file.read_bytes()
    # The reverse: what the CLI wrote, read from Python, is the same trajectory exactly.
    back = ff.read_trajectory(cli_file)
    if fmt == "json":
        np.testing.assert_array_equal(back.coefficients, planned.trajectory.coefficients)
    assert ff.format_crazyflie_csv(back) == cli_file.read_text() if fmt == "crazyflie" else True


@pytest.mark.parametrize("suffix,fmt", [("json", "json"), ("csv", "crazyflie")])
def test_python_files_read_by_the_cli(cli, three_waypoints, tmp_path, suffix, fmt):
    # The CLI reads the Python file and writes the reference it flew as trajectory.json:
    # that must be the Python trajectory, bit for bit.
    source = tmp_path / f"py.{suffix}"
    ff.write_trajectory(source, three_waypoints, format=fmt)
    run(cli, "fly", "--trajectory", source, "--out", tmp_path / "cli")
    expected = ff.read_trajectory(source)
    flown = ff.read_trajectory(tmp_path / "cli" / "trajectory.json")
    np.testing.assert_array_equal(flown.coefficients, expected.coefficients)
    np.testing.assert_array_equal(flown.durations, expected.durations)
    if fmt == "json":
        assert (tmp_path / "cli" / "trajectory.json").read_bytes() == source.read_bytes()


def test_flight_files_equal_the_cli(cli, survey, tmp_path):
    run(cli, "fly", survey, "--out", tmp_path / "cli")
    planned = ff.plan_waypoints(ff.read_waypoints(survey))
    flight = ff.fly(ff.vehicle("crazyflie"), planned.trajectory)
    ff.write_flight(tmp_path / "py", flight, source=str(survey))
    for name in ("trajectory.json", "log.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    cli_summary = (tmp_path / "cli" / "summary.json").read_text()
    assert flight.metrics.rms_position_error > 0
    assert ff.flight_summary_json(flight, str(survey)) == cli_summary
    assert (tmp_path / "py" / "summary.json").read_text() == cli_summary


def test_crazyswarm_fixture_round_trip(source_dir, tmp_path):
    fixture = source_dir / "tests" / "data" / "crazyswarm-traj0.csv"
    traj = ff.read_crazyflie_csv(fixture)
    assert traj.dimension == 4 and traj.degree == 7
    ff.write_crazyflie_csv(tmp_path / "out.csv", traj)
    back = ff.read_crazyflie_csv(tmp_path / "out.csv")
    np.testing.assert_array_equal(back.coefficients, traj.coefficients)
    # Independent of the reader: numpy's own parse of the same file.
    table = np.loadtxt(fixture, delimiter=",", skiprows=1, usecols=range(33), ndmin=2)
    np.testing.assert_array_equal(traj.durations, table[:, 0])
    np.testing.assert_array_equal(traj.coefficients[:, 0, :], table[:, 1:9])
