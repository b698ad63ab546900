"""The batch flatness map from numpy against the C++ single-sample map: the same numbers,
bit for bit, whether a sample comes alone, in a batch, or from the CLI (flatflight flat, which
calls flatness::flat_state once per sample and writes shortest round-trip decimals)."""
import subprocess

import numpy as np
import pytest

import flatflight as ff


@pytest.fixture
def yawing():
    # A 4-D trajectory (yaw turning) with non-trivial attitude everywhere.
    w = np.array([[0, 0, 1, 0], [1, 2, 1.5, 0.8], [3, 1, 1, -0.5], [4, -1, 2, 1.0]], float)
    traj, _ = ff.plan(w, [1.0, 1.3, 1.1])
    return traj


def test_batch_rows_equal_single_samples(crazyflie, yawing):
    t = np.linspace(0.0, yawing.total_duration, 257)
    batch = ff.flat_state(crazyflie, yawing, t)
    for k in range(0, t.size, 8):
        single = ff.flat_state(crazyflie, ff.sample_flat_output(yawing, t[k]))
        for key, value in single.items():
            np.testing.assert_array_equal(batch[key][k], value, err_msg=f"{key} at sample {k}")


def test_dict_of_samples_equals_trajectory_samples(crazyflie, yawing):
    t = np.linspace(0.0, yawing.total_duration, 64)
    from_trajectory = ff.flat_state(crazyflie, yawing, t)
    flats = ff.flat_outputs(yawing, t)
    from_samples = ff.flat_state(crazyflie, flats)
    for key in ("R_WB", "omega_B", "omega_dot_B", "thrust", "rotor_speeds"):
        np.testing.assert_array_equal(from_samples[key], from_trajectory[key])


def test_lean_map_equals_full_map(crazyflie, yawing):
    t = np.linspace(0.0, yawing.total_duration, 64)
    full = ff.flat_state(crazyflie, yawing, t)
    lean = ff.flat_inputs(crazyflie, yawing, t)
    for key in ("R_WB", "omega_B", "omega_dot_B", "thrust", "moment_B"):
        np.testing.assert_allclose(lean[key], full[key], rtol=1e-12, atol=1e-12)


def test_batch_equals_the_cli(cli, crazyflie, yawing, tmp_path):
    path = tmp_path / "t.json"
    ff.write_trajectory(path, yawing)
    out = tmp_path / "flat.csv"
    rate = 50.0
    subprocess.run([cli, "flat", "--trajectory", str(path), "--vehicle", "crazyflie", "--rate",
                    str(rate), "--out", str(out)], check=True, capture_output=True)
    header = out.read_text().splitlines()[0].split(",")
    cols = dict(zip(header, np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2).T))
    t = np.arange(cols["t"].size) / rate
    np.testing.assert_array_equal(cols["t"], t)
    s = ff.flat_state(crazyflie, yawing, t)
    np.testing.assert_array_equal(np.stack([cols[c] for c in ("x", "y", "z")], 1), s["position"])
    np.testing.assert_array_equal(np.stack([cols[c] for c in ("qw", "qx", "qy", "qz")], 1),
                                  s["quaternion_wxyz"])
    np.testing.assert_array_equal(np.stack([cols[c] for c in ("wx", "wy", "wz")], 1), s["omega_B"])
    np.testing.assert_array_equal(np.stack([cols[c] for c in ("dwx", "dwy", "dwz")], 1),
                                  s["omega_dot_B"])
    np.testing.assert_array_equal(cols["thrust"], s["thrust"])
    np.testing.assert_array_equal(cols["thrust_acc"], s["thrust_acceleration"])
    np.testing.assert_array_equal(np.stack([cols[f"f{i}"] for i in range(1, 5)], 1),
                                  s["rotor_forces"])


def test_inverse_map_recovers_the_flat_outputs(crazyflie, yawing):
    # Independent of the forward code's internals: forward then inverse is the identity.
    t = np.linspace(0.05, yawing.total_duration - 0.05, 200)
    s = ff.flat_state(crazyflie, yawing, t)
    back = ff.flat_output_from_state(crazyflie, s)
    for key in ("position", "velocity", "acceleration", "jerk", "snap"):
        np.testing.assert_allclose(back[key], s[key], rtol=1e-8, atol=1e-8, err_msg=key)
    np.testing.assert_allclose(back["yaw"], s["yaw"], atol=1e-10)
    np.testing.assert_allclose(back["yaw_rate"], s["yaw_rate"], atol=1e-8)


def test_planar_map_round_trip():
    params = ff.PlanarParams(mass=0.03, inertia_xx=1.657e-5)
    traj, _ = ff.plan(np.array([[0, 1], [1, 1.5], [2, 1]], float), [1.0, 1.0])
    t = np.linspace(0.0, 2.0, 101)
    state = ff.planar_flat_state(params, traj, t)
    # Thrust balances gravity plus the commanded acceleration: u1 = m |a + g e_z|.
    a = traj.evaluate(t, 2)
    np.testing.assert_allclose(state["u1"], 0.03 * np.hypot(a[:, 0], a[:, 1] + 9.81), rtol=1e-12)
    back = ff.planar_flat_output(params, state)
    np.testing.assert_allclose(back["position"], traj.evaluate(t), atol=1e-12)
    np.testing.assert_allclose(back["snap"], traj.evaluate(t, 4), rtol=1e-7, atol=1e-6)


def test_singular_sample_is_named_or_flagged(crazyflie):
    flats = {"acceleration": np.array([[0, 0, 0], [0, 0, -9.81], [0, 0, 0]], float)}
    with pytest.raises(ff.SingularityError) as e:
        ff.flat_state(crazyflie, flats)
    assert e.value.index == 1 and e.value.kind == "free_fall"
    flagged = ff.flat_state(crazyflie, flats, on_singular="flag")
    assert list(flagged["singularity"] != 0) == [False, True, False]


# ---- output arrays: one block per call, or the caller's arrays (out=) -----------------------

def test_out_writes_into_the_given_arrays_bit_identically(crazyflie, yawing):
    t = np.linspace(0.0, yawing.total_duration, 301)
    fresh = ff.flat_state(crazyflie, yawing, t)
    out = {k: np.full_like(v, 7) for k, v in fresh.items()}
    got = ff.flat_state(crazyflie, yawing, t, out=out)
    assert set(got) == set(fresh)
    for key, value in fresh.items():
        assert got[key] is out[key], key
        np.testing.assert_array_equal(out[key], value, err_msg=key)
    # A second call into the same arrays with other samples overwrites every row.
    t2 = t[::-1].copy()
    ff.flat_state(crazyflie, yawing, t2, out=out)
    np.testing.assert_array_equal(out["R_WB"], ff.flat_state(crazyflie, yawing, t2)["R_WB"])


def test_out_for_the_lean_inverse_and_planar_maps(crazyflie, yawing):
    t = np.linspace(0.0, yawing.total_duration, 101)
    for fn, arg in ((ff.flat_inputs, (crazyflie, yawing, t)),
                    (ff.flat_outputs, (yawing, t))):
        fresh = fn(*arg)
        out = {k: np.zeros_like(v) for k, v in fresh.items()}
        fn(*arg, out=out)
        for key in fresh:
            np.testing.assert_array_equal(out[key], fresh[key], err_msg=f"{fn.__name__} {key}")
    state = ff.flat_state(crazyflie, yawing, t)
    fresh = ff.flat_output_from_state(crazyflie, state)
    out = {k: np.zeros_like(v) for k, v in fresh.items()}
    ff.flat_output_from_state(crazyflie, state, out=out)
    for key in fresh:
        np.testing.assert_array_equal(out[key], fresh[key], err_msg=key)
    params = ff.PlanarParams(mass=0.03, inertia_xx=1.4e-5)
    planar, _ = ff.plan(np.array([[0, 1], [1, 2], [2, 1.5]], float), [1.0, 1.2])
    tp = np.linspace(0.0, planar.total_duration, 50)
    fresh = ff.planar_flat_state(params, planar, tp)
    out = {k: np.zeros_like(v) for k, v in fresh.items()}
    ff.planar_flat_state(params, planar, tp, out=out)
    back = ff.planar_flat_output(params, fresh)
    back_out = {k: np.zeros_like(v) for k, v in back.items()}
    ff.planar_flat_output(params, fresh, out=back_out)
    for a, b in ((out, fresh), (back_out, back)):
        for key in b:
            np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def test_out_flags_singular_rows(crazyflie):
    # Sample 1 is in free fall (acceleration -g): its row zeroed, its code set.
    acc = np.array([[0, 0, 0], [0, 0, -9.81], [1, 0, 0]], float)
    fresh = ff.flat_state(crazyflie, {"acceleration": acc}, on_singular="flag")
    out = {k: np.full_like(v, 3) for k, v in fresh.items()}
    ff.flat_state(crazyflie, {"acceleration": acc}, on_singular="flag", out=out)
    assert list(out["singularity"]) == [0, int(ff.Singularity.free_fall), 0]
    assert not out["R_WB"][1].any()
    for key in fresh:
        np.testing.assert_array_equal(out[key], fresh[key], err_msg=key)


def test_bad_out_names_the_array(crazyflie, yawing):
    t = np.linspace(0.0, 1.0, 10)
    good = ff.flat_state(crazyflie, yawing, t)

    def with_(**change):
        out = {k: np.zeros_like(v) for k, v in good.items()}
        out.update(change)
        return {k: v for k, v in out.items() if v is not None}

    cases = [
        (with_(thrust=np.zeros(11)), r"out\.thrust: must be a float64 array of shape \(10,\)"),
        (with_(thrust=np.zeros(10, np.float32)), r"out\.thrust: must be a float64"),
        (with_(R_WB=np.zeros((10, 3, 3), order="F")[::1, :, :].transpose(0, 2, 1)),
         r"out\.R_WB: must be writeable and C-contiguous"),
        (with_(omega_B=None), r"out\.omega_B: is required"),
        (with_(thrusts=np.zeros(10)), r"out\.thrusts: is not an output of this call"),
        (with_(negative_rotor_force=np.zeros(10)), r"out\.negative_rotor_force: must be a bool"),
    ]
    for out, message in cases:
        with pytest.raises(ValueError, match=message):
            ff.flat_state(crazyflie, yawing, t, out=out)
    ro = with_()
    ro["thrust"].flags.writeable = False
    with pytest.raises(ValueError, match=r"out\.thrust: must be writeable"):
        ff.flat_state(crazyflie, yawing, t, out=ro)
    with pytest.raises(ValueError, match=r"out: applies to arrays of samples"):
        ff.flat_state(crazyflie, yawing, 0.5, out=with_())
    with pytest.raises(ValueError, match=r"out: must be a dict"):
        ff.flat_state(crazyflie, yawing, t, out=[1, 2])


def test_a_kept_column_outlives_later_calls(crazyflie, yawing):
    # Columns of a large call are views into one block that is reused once every view is
    # gone; a column still held must keep its block (and its numbers).
    t = np.linspace(0.0, yawing.total_duration, 20_000)
    thrust = ff.flat_state(crazyflie, yawing, t)["thrust"]
    expected = thrust.copy()
    for _ in range(3):
        other = ff.flat_state(crazyflie, yawing, t[::-1].copy())
        assert not np.shares_memory(other["thrust"], thrust)
        del other
    np.testing.assert_array_equal(thrust, expected)
    # Columns are aligned to cache lines and do not overlap.
    s = ff.flat_state(crazyflie, yawing, t)
    arrays = list(s.values())
    for i, a in enumerate(arrays):
        assert a.ctypes.data % 64 == 0
        assert a.flags.writeable and a.flags.c_contiguous
        for b in arrays[i + 1:]:
            assert not np.shares_memory(a, b)
