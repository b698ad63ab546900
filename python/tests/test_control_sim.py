"""Controllers one step at a time, the closed loop, basin inequalities, Monte Carlo, the
obstacle planner, and the GIL released around long calls."""
import threading
import time

import numpy as np
import pytest

import flatflight as ff


def test_geometric_step_at_the_reference_is_the_feed_forward(crazyflie, three_waypoints):
    # On the reference (zero errors) the geometric controller commands exactly the
    # flatness map's thrust and moment: an independent check of both.
    controller = ff.GeometricController(crazyflie)
    t = 0.8
    ref = ff.reference_at(crazyflie, three_waypoints, t)
    s = ff.flat_state(crazyflie, three_waypoints, t)
    state = ff.hover_state(crazyflie)
    state.position = s["position"]
    state.velocity = s["velocity"]
    state.R_WB = s["R_WB"]
    state.omega_B = s["omega_B"]
    command = controller.compute(state, ref)
    np.testing.assert_allclose(command.thrust, s["thrust"], rtol=1e-9)
    np.testing.assert_allclose(command.moment_B, s["moment_B"], atol=1e-12)


def test_own_loop_equals_the_simulator_in_hover(crazyflie):
    # A user's loop (compute, then integrate) holds hover: the command is the hover thrust.
    controller = ff.HoverController(crazyflie)
    ref = ff.Reference.hover([0.0, 0.0, 1.0])
    state = ff.hover_state(crazyflie, [0.0, 0.0, 1.0])
    command = controller.compute(state, ref)
    assert command.thrust == pytest.approx(crazyflie.mass * 9.81, rel=1e-12)


def test_track_feed_forward_helps(crazyflie):
    traj, _ = ff.plan(np.array([[0, 0, 1], [1.5, 1, 1.5], [3, 0, 1]], float), [1.2, 1.2])
    with_ff = ff.track(crazyflie, traj)
    without = ff.track(crazyflie, traj, feed_forward=False)
    assert not with_ff["diverged"]
    assert with_ff["rms_position_error"] < 0.05
    assert with_ff["rms_position_error"] < without["rms_position_error"]
    err = np.linalg.norm(with_ff["position"] - np.stack(
        [with_ff["x_ref"], with_ff["y_ref"], with_ff["z_ref"]], axis=1), axis=1)
    np.testing.assert_allclose(err, with_ff["position_error"], atol=1e-15)


def test_log_columns_and_structured_array(crazyflie, three_waypoints):
    flight = ff.fly(crazyflie, three_waypoints)
    columns = flight.log.to_dict()
    table = flight.log.to_numpy()
    assert table.shape == columns["t"].shape
    np.testing.assert_array_equal(np.diff(columns["t"]) > 0, True)
    # The quaternion is unit and describes R_WB.
    q = columns["quaternion_wxyz"]
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(ff.rotation_from_quaternion_wxyz(q), columns["R_WB"], atol=1e-12)


def test_basin_inequalities_at_zero_error(crazyflie):
    R = np.eye(3)
    m = ff.basin_margins(R, R, np.zeros(3), crazyflie.inertia)
    assert m["psi"] == 0.0 and m["tracking_guaranteed"]
    # Upside down: psi = 2, outside every guarantee.
    flip = np.diag([1.0, -1.0, -1.0])
    m = ff.basin_margins(flip, R, np.zeros(3), crazyflie.inertia)
    assert m["psi"] == pytest.approx(2.0) and not m["tracking_guaranteed"]


def test_monte_carlo_small_study(crazyflie):
    options = ff.MonteCarloOptions()
    options.trials = 16
    options.duration = 1.0
    options.threads = 2
    outcomes = ff.run_trials(crazyflie, ff.GeometricController(crazyflie), options)
    d = outcomes.to_dict()
    assert len(outcomes) == 16
    assert set(d) >= {"converged"}
    again = ff.run_trials(crazyflie, ff.GeometricController(crazyflie), options)
    np.testing.assert_array_equal(again.to_dict()["converged"], d["converged"])


def test_obstacle_planner_keeps_its_clearance(crazyflie):
    world = ff.World(ff.AlignedBox([-1, -2, 0], [5, 2, 3]),
                     [ff.AlignedBox([1.5, -0.5, 0], [2.5, 0.5, 3])])
    problem = ff.PlanningProblem(world, [[0, 0, 1], [4, 0, 1]])
    plan = ff.plan_in_world(problem, crazyflie)
    assert plan.feasible
    # Independent of the planner's certificate: dense samples to the box.
    p = plan.trajectory.evaluate(np.linspace(0, plan.trajectory.total_duration, 4000))[:, :3]
    gap = np.maximum(np.maximum([1.5, -0.5, 0] - p, p - [2.5, 0.5, 3]), 0)
    assert np.linalg.norm(gap, axis=1).min() >= plan.clearance["lower"] - 1e-9
    assert plan.clearance["lower"] >= plan.clearance_required - 1e-9


def test_window_passage(crazyflie):
    plan = ff.plan_in_world(ff.slot_window_problem(0.12), crazyflie)
    assert plan.window is not None and abs(plan.window["roll"]) > 0.3


def test_gil_is_released_in_long_calls(crazyflie):
    # Two threads each running a batch map take less wall time together than in sequence
    # when the GIL is released (2 cores). Only checked where the machine has 2 idle cores:
    # the assertion is on the work overlapping, not on a speed.
    traj, _ = ff.plan(np.array([[0, 0, 1], [1.5, 1, 1.5], [3, 0, 1]], float), [1.2, 1.2])
    t = np.linspace(0, 2.4, 400_000)
    inside = []

    def work():
        inside.append(time.perf_counter())
        ff.flat_state(crazyflie, traj, t)
        inside.append(time.perf_counter())

    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=ticker)
    th.start()
    work()
    stop.set()
    th.join()
    # The Python ticker ran while the C++ batch was running: the GIL was not held.
    during = [x for x in ticks if inside[0] < x < inside[1]]
    assert len(during) >= 5
