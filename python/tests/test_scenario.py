"""The scenario runner from Python against `flatflight run` (the built CLI): the same summary,
the same files, the same verdicts; bad input raises ValueError naming the file, line and key."""
import json
import subprocess
import threading
import time

import numpy as np
import pytest

import flatflight as ff


@pytest.fixture
def sequenced(source_dir):
    return source_dir / "scenarios" / "window-sequenced.yaml"


def cli_run(cli, scenario, out):
    p = subprocess.run([cli, "run", str(scenario), "--out", str(out), "--quiet"],
                       capture_output=True, text=True)
    return p.returncode, json.loads((out / "summary.json").read_text())


def test_summary_equals_the_cli_summary_json(cli, sequenced, tmp_path):
    code, expected = cli_run(cli, sequenced, tmp_path / "cli")
    assert code == 0
    run = ff.run_scenario(sequenced)  # an os.PathLike, as given to the CLI
    assert run.summary == expected
    assert run.passed and expected["passed"] and run.failure == ""
    assert run.summary["criteria"] and all("value" in c for c in run.summary["criteria"])
    assert [p["name"] for p in run.summary["phases"]] == [
        p["name"] for p in expected["phases"]]


def test_out_writes_the_cli_files(cli, sequenced, tmp_path):
    cli_run(cli, sequenced, tmp_path / "cli")
    run = ff.run_scenario(str(sequenced), tmp_path / "py")
    for name in ["summary.json", "world.json"] + [f"log-{v}.csv" for v in run.vehicles]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert not (tmp_path / "py" / "report.html").exists()
    # The structured log holds the numbers of log-<name>.csv, column for column.
    name = run.vehicles[0]
    log = run.logs[name]
    csv = tmp_path / "py" / f"log-{name}.csv"
    header = csv.read_text().splitlines()[0].split(",")
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert list(log.dtype.names) == header
    for j, column in enumerate(header):
        np.testing.assert_array_equal(log[column], table[:, j], err_msg=column)
    cols = run.columns[name]
    np.testing.assert_array_equal(cols["position"][:, 2], log["z"])
    np.testing.assert_array_equal(cols["phase"], log["phase"])
    # Phases switch in the log where the summary says they start.
    starts = [p["start"] for p in run.summary["vehicles"][0]["phases"]]
    switches = cols["t"][1:][np.diff(cols["phase"]) != 0]
    np.testing.assert_allclose(switches, starts[1:], atol=1.0 / run.summary["log_rate_hz"])


def test_text_and_dict_fly_the_same_scenario(sequenced):
    from_file = ff.run_scenario(sequenced)
    text = sequenced.read_text()
    from_text = ff.run_scenario(text, base=sequenced.parent)
    assert from_text.summary["criteria"] == from_file.summary["criteria"]
    assert from_text.summary["source"] == "<text>"


def test_a_broken_scenario_fails_with_its_reason(cli, source_dir, tmp_path):
    broken = source_dir / "scenarios" / "broken" / "window-sequenced-narrow.yaml"
    code, expected = cli_run(cli, broken, tmp_path / "cli")
    assert code == 4
    run = ff.run_scenario(broken)
    assert not run.passed and run.summary == expected and not expected["passed"]
    assert "box keeps 5 mm from the frame" in run.failure
    failed = [c for c in run.summary["criteria"] if not c["passed"]]
    assert failed and failed[0]["name"] in run.failure


MINIMAL = """format: flatflight-scenario
version: 1
name: hover
settings: {duration: 1.0}
vehicles:
  - name: a
    preset: crazyflie
    start: {position: [0, 0, 1]}
    reference: {hover: {position: [0, 0, 1]}}
criteria:
  - {vehicle: a, metric: max_position_error, max: 0.01}
"""


def test_bad_keys_raise_value_error_naming_them(tmp_path):
    assert ff.run_scenario(MINIMAL).passed
    bad = MINIMAL.replace("    preset: crazyflie", "    preset: crazyflie\n    colour: red")
    with pytest.raises(ValueError, match=r"<text>:8: vehicles\[0\]\.colour") as e:
        ff.run_scenario(bad)
    assert isinstance(e.value, ff.InputError) and e.value.line == 8
    path = tmp_path / "bad.yaml"
    path.write_text(bad)
    with pytest.raises(ValueError, match=r"bad\.yaml:8: vehicles\[0\]\.colour"):
        ff.run_scenario(path)
    with pytest.raises(ValueError, match=r"missing\.yaml"):
        ff.run_scenario(str(tmp_path / "missing.yaml"))
    with pytest.raises(ValueError, match=r"metric"):
        ff.run_scenario(MINIMAL.replace("max_position_error", "max_position_eror"))
    with pytest.raises(ValueError, match=r"scenario: must be a path, YAML text or a dict"):
        ff.run_scenario(42)


def test_a_dict_scenario_names_its_keys():
    d = {"format": "flatflight-scenario", "version": 1, "name": "hover", "settings": {"duration": 1.0},
         "vehicles": [{"name": "a", "preset": "crazyflie",
                       "start": {"position": np.array([0.0, 0.0, 1.0])},
                       "reference": {"hover": {"position": [0, 0, 1]}}}],
         "criteria": [{"vehicle": "a", "metric": "max_position_error", "max": 0.01}]}
    run = ff.run_scenario(d)
    assert run.passed and run.summary["source"] == "<dict>"
    d["vehicles"][0]["controller"] = {"type": "pid"}
    with pytest.raises(ValueError, match=r"<dict>:\d+: vehicles\[0\]\.controller\.type"):
        ff.run_scenario(d)
    d["vehicles"][0]["controller"] = {"type": "geometric"}
    d["settings"]["duration"] = float("nan")
    with pytest.raises(ValueError, match=r"scenario: cannot be written"):
        ff.run_scenario(d)


def test_the_gil_is_released_while_flying(source_dir):
    # Three vehicles at 2 kHz for 30 s (pico.yaml flies 4 s): some 0.5 s of simulation.
    pico = (source_dir / "scenarios" / "pico.yaml").read_text()
    pico = pico.replace("duration: 4.0", "duration: 30.0")
    assert "duration: 30.0" in pico
    span = {}

    def fly():
        span["start"] = time.perf_counter()
        ff.run_scenario(pico)
        span["end"] = time.perf_counter()

    thread = threading.Thread(target=fly)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    thread.join()
    inside = [t for t in ticks if span["start"] + 0.02 < t < span["end"] - 0.02]
    assert span["end"] - span["start"] > 0.1
    assert len(inside) > 10
