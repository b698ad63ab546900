"""Vehicles, trajectories and the flatness map against independent numbers: the analytic
free fall, the reference problem's published cost, finite differences."""
import numpy as np
import pytest

import flatflight as ff


def test_presets_and_allocation(crazyflie):
    assert ff.preset_names() == ["crazyflie", "hummingbird", "plus", "pico"]
    assert crazyflie.mass == 0.03
    np.testing.assert_array_equal(np.diag(crazyflie.inertia), [1.657e-5, 1.666e-5, 2.926e-5])
    forces = 2.3e-8 * crazyflie.hover_rotor_speeds() ** 2
    np.testing.assert_allclose(crazyflie.allocation @ forces, [0.03 * 9.81, 0, 0, 0], atol=1e-15)


def test_parameters_are_overridden_and_checked():
    heavy = ff.vehicle("crazyflie", mass=0.06)
    assert heavy.mass == 0.06
    # Hover thrust is m g: doubling the mass doubles the hover forces.
    np.testing.assert_allclose(heavy.hover_rotor_speeds() ** 2,
                               2 * ff.vehicle("crazyflie").hover_rotor_speeds() ** 2, rtol=1e-12)
    with pytest.raises(ValueError, match="mass"):
        ff.vehicle("crazyflie", mass=-1.0)
    with pytest.raises(ValueError, match="wingspan"):
        ff.vehicle("crazyflie", wingspan=1.0)
    with pytest.raises(ValueError, match="unknown preset 'blimp'"):
        ff.preset("blimp")


def test_free_fall_is_analytic(crazyflie):
    log = ff.simulate_open_loop(crazyflie, [0, 0, 0, 0], 1.0, initial_velocity=[1.0, 0.0, 0.0])
    t = log["t"]
    assert log["position"].shape == (101, 3)
    np.testing.assert_allclose(log["position"][:, 0], t, atol=1e-12)
    np.testing.assert_allclose(log["position"][:, 2], -0.5 * 9.81 * t**2, atol=1e-12)


def test_wrong_rotor_count(crazyflie):
    with pytest.raises(ValueError, match="rotor_speeds"):
        ff.simulate_open_loop(crazyflie, [1, 2, 3], 1.0)


def reference_waypoints(n):
    # The reference problem: std::mt19937(42), coord = -10 + 20 * gen() / 2^32. numpy's
    # RandomState(42) is the same MT19937 generator with the same seeding.
    rs = np.random.RandomState(42)
    raw = rs.randint(0, 2**32, size=3 * (n + 1), dtype=np.uint64).astype(np.float64)
    return (-10.0 + 20.0 * raw / 4294967296.0).reshape(n + 1, 3)


def test_reference_problem_cost():
    traj, cost = ff.plan(reference_waypoints(10), [1.0] * 10, 4)
    assert cost / 3.761692193543e06 == pytest.approx(1.0, abs=1e-11)
    assert traj.degree == 7
    np.testing.assert_allclose(traj.evaluate(0.0), reference_waypoints(10)[0], atol=1e-12)
    np.testing.assert_allclose(traj.evaluate(0.0, 1), [0, 0, 0], atol=1e-12)


def test_derivatives_match_finite_differences(three_waypoints):
    t = np.linspace(0.1, 3.4, 50)
    h = 1e-5
    fd = (three_waypoints.evaluate(t + h) - three_waypoints.evaluate(t - h)) / (2 * h)
    np.testing.assert_allclose(three_waypoints.evaluate(t, 1), fd, atol=1e-8)


def test_solver_with_fixed_derivatives_and_orders():
    # A velocity fixed at the middle waypoint is met; the solution's cost is no lower than
    # the free one's (a constraint cannot help the optimum).
    w = np.array([[0, 0, 1], [1, 2, 1.5], [3, 1, 1]], float)
    free = ff.solve_minimum_derivative(ff.MinimumDerivativeProblem("snap", w, [1.5, 2.0]))
    problem = ff.MinimumDerivativeProblem("snap", w, [1.5, 2.0])
    problem.fix(1, 1, [0.5, 0.0, 0.0])
    fixed = ff.solve_minimum_derivative(problem)
    np.testing.assert_allclose(fixed.trajectory.evaluate(1.5, 1), [0.5, 0, 0], atol=1e-9)
    assert fixed.cost >= free.cost
    jerk, _ = ff.plan(w, [1.5, 2.0], "jerk")
    assert jerk.degree == 5


def test_body_rates_are_rt_rdot(crazyflie):
    traj, _ = ff.plan(np.array([[0, 0, 1], [1, 2, 1.5], [3, 1, 1]], float), [1.0, 1.2])
    t, h = 0.7, 1e-6
    s = ff.flat_state(crazyflie, traj, t)
    R_dot = (ff.flat_state(crazyflie, traj, t + h)["R_WB"]
             - ff.flat_state(crazyflie, traj, t - h)["R_WB"]) / (2 * h)
    W = s["R_WB"].T @ R_dot
    np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], s["omega_B"], atol=1e-7)
    J = crazyflie.inertia
    u2 = J @ s["omega_dot_B"] + np.cross(s["omega_B"], J @ s["omega_B"])
    np.testing.assert_allclose(u2, s["moment_B"], atol=1e-12)
    np.testing.assert_allclose(crazyflie.allocation @ s["rotor_forces"],
                               np.concatenate([[s["thrust"]], s["moment_B"]]), atol=1e-12)


def test_feasibility(crazyflie, three_waypoints):
    assert ff.check_feasibility(crazyflie, three_waypoints).feasible
    fast = three_waypoints.time_scaled(0.05)  # 20x faster: beyond the rotors
    assert not ff.check_feasibility(crazyflie, fast).feasible


def test_reprs_name_the_type(crazyflie, three_waypoints):
    assert "Trajectory" in repr(three_waypoints)
    assert "crazyflie" in repr(crazyflie)
