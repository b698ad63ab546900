"""Bad input raises ValueError (flatflight.InputError) naming the field; nothing aborts."""
import numpy as np
import pytest

import flatflight as ff


@pytest.mark.parametrize("call,field", [
    (lambda v, t: ff.plan(np.zeros((3, 3)), [1.0, -1.0]), "durations"),
    (lambda v, t: ff.plan(np.zeros((3, 3)), [1.0, 1.0], "crackle"), "order"),
    (lambda v, t: ff.plan(np.zeros((3, 3)), [1.0]), "durations"),
    (lambda v, t: t.evaluate(np.array([0.0, np.nan])), "t"),
    (lambda v, t: ff.flat_state(v, {"acceleration": np.zeros((4, 2))}), "acceleration"),
    (lambda v, t: ff.flat_state(v, t, [0.1], on_singular="ignore"), "on_singular"),
    (lambda v, t: ff.hover_state(v, [0.0, 1.0]), "position"),
    (lambda v, t: ff.fly(v, t, controller="pid"), "controller"),
    (lambda v, t: ff.fly(v, t, physics_dt=-1.0), "physics_dt"),
    (lambda v, t: ff.write_trajectory("x.bin", t, format="bin"), "format"),
    (lambda v, t: ff.parse_trajectory_json('{"format": "flatflight-trajectory"}', "t.json"),
     "t.json"),
    (lambda v, t: ff.World(ff.AlignedBox([0, 0, 0], [-1, 1, 1])), "bounds"),
    (lambda v, t: ff.PlanningProblem(ff.World(ff.AlignedBox([0, 0, 0], [5, 5, 3])),
                                     [[1, 1, 1], [4, 4]]), "waypoints"),
    (lambda v, t: ff.Polytope([[1, 0, 0]], [1.0, 2.0]), "offsets"),
])
def test_value_error_names_the_field(crazyflie, three_waypoints, call, field):
    with pytest.raises(ValueError, match=field) as e:
        call(crazyflie, three_waypoints)
    assert isinstance(e.value, ff.InputError)


def test_input_error_carries_file_line_and_field(tmp_path):
    path = tmp_path / "w.yaml"
    path.write_text("waypoints:\n  - [0, 0, 1]\n  - [1, nope, 1]\n")
    with pytest.raises(ff.InputError) as e:
        ff.read_waypoints(path)
    assert "w.yaml" in str(e.value) and e.value.line > 0


def test_missing_file_is_an_error_not_a_crash(tmp_path):
    with pytest.raises((ValueError, RuntimeError), match="missing.json"):
        ff.read_trajectory(tmp_path / "missing.json")


def test_wrong_state_shape_never_reaches_eigen(crazyflie):
    s = ff.hover_state(crazyflie)
    with pytest.raises(ValueError, match="rotor_speeds"):
        s.rotor_speeds = np.ones(9)
    with pytest.raises(ValueError, match="position"):
        s.position = [1.0, 2.0]
