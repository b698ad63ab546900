"""Tests of the Python module against independent numbers (analytic solutions, finite
differences, the reference problem's published cost). Run with Debian's /usr/bin/python3."""
import math
import os
import tempfile
import unittest

import numpy as np

import flatflight as ff


class VehicleTest(unittest.TestCase):
    def test_presets_and_allocation(self):
        self.assertEqual(ff.preset_names(), ["crazyflie", "hummingbird", "plus", "pico"])
        cf = ff.preset("crazyflie")
        self.assertEqual(cf.mass, 0.03)
        np.testing.assert_array_equal(np.diag(cf.inertia), [1.657e-5, 1.666e-5, 2.926e-5])
        w = cf.hover_rotor_speeds()
        forces = 2.3e-8 * w**2
        np.testing.assert_allclose(cf.allocation @ forces, [0.03 * 9.81, 0, 0, 0], atol=1e-15)
        forces, achieved, saturated = cf.mix(0.03 * 9.81, [0.0, 0.0, 1.0])
        self.assertTrue(saturated)
        self.assertAlmostEqual(achieved[0], 0.03 * 9.81, places=14)

    def test_bad_preset_raises_value_error_naming_the_field(self):
        with self.assertRaisesRegex(ValueError, "vehicle: unknown preset 'blimp'"):
            ff.preset("blimp")


class SimulationTest(unittest.TestCase):
    def test_free_fall_is_analytic(self):
        log = ff.simulate_open_loop(ff.preset("crazyflie"), [0, 0, 0, 0], 1.0,
                                    initial_velocity=[1.0, 0.0, 0.0])
        t = log["t"]
        self.assertEqual(log["position"].shape, (101, 3))
        np.testing.assert_allclose(log["position"][:, 0], t, atol=1e-12)
        np.testing.assert_allclose(log["position"][:, 2], -0.5 * 9.81 * t**2, atol=1e-12)

    def test_wrong_rotor_count(self):
        with self.assertRaisesRegex(ValueError, "rotor_speeds: the crazyflie has 4 rotors, got 3"):
            ff.simulate_open_loop(ff.preset("crazyflie"), [1, 2, 3], 1.0)


class PlanTest(unittest.TestCase):
    @staticmethod
    def reference_waypoints(n):
        # The reference problem: std::mt19937(42), coord = -10 + 20 * gen() / 2^32. numpy's
        # RandomState(42) is the same MT19937 generator with the same seeding.
        rs = np.random.RandomState(42)
        raw = rs.randint(0, 2**32, size=3 * (n + 1), dtype=np.uint64).astype(np.float64)
        return (-10.0 + 20.0 * raw / 4294967296.0).reshape(n + 1, 3)

    def test_reference_problem_cost(self):
        traj, cost = ff.plan(self.reference_waypoints(10), [1.0] * 10, 4)
        self.assertAlmostEqual(cost / 3.761692193543e06, 1.0, places=11)
        self.assertEqual(traj.degree, 7)
        np.testing.assert_allclose(traj.evaluate(0.0), self.reference_waypoints(10)[0], atol=1e-12)
        np.testing.assert_allclose(traj.evaluate(0.0, 1), [0, 0, 0], atol=1e-12)

    def test_derivatives_match_finite_differences(self):
        traj, _ = ff.plan(np.array([[0, 0, 1], [1, 2, 1.5], [3, 1, 1]], float), [1.5, 2.0])
        t = np.linspace(0.1, 3.4, 50)
        h = 1e-5
        fd = (traj.evaluate(t + h) - traj.evaluate(t - h)) / (2 * h)
        np.testing.assert_allclose(traj.evaluate(t, 1), fd, atol=1e-8)

    def test_round_trip_through_a_file(self):
        traj, _ = ff.plan(np.array([[0, 0, 1], [1, 2, 1.5], [3, 1, 1]], float), [1.5, 2.0])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "t.json")
            ff.write_trajectory(path, traj, "json")
            back = ff.read_trajectory(path)
        np.testing.assert_array_equal(back.coefficients, traj.coefficients)

    def test_bad_durations(self):
        with self.assertRaisesRegex(ValueError, "durations"):
            ff.plan(np.zeros((3, 3)), [1.0, -1.0])


class FlatnessTest(unittest.TestCase):
    def test_body_rates_are_rt_rdot(self):
        vehicle = ff.preset("crazyflie")
        traj, _ = ff.plan(np.array([[0, 0, 1], [1, 2, 1.5], [3, 1, 1]], float), [1.0, 1.2])
        t, h = 0.7, 1e-6
        s = ff.flat_state(vehicle, traj, t)
        R_dot = (ff.flat_state(vehicle, traj, t + h)["R"] - ff.flat_state(vehicle, traj, t - h)["R"]) / (2 * h)
        W = s["R"].T @ R_dot
        np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], s["omega"], atol=1e-7)
        u2 = vehicle.inertia @ s["omega_dot"] + np.cross(s["omega"], vehicle.inertia @ s["omega"])
        np.testing.assert_allclose(u2, s["moment"], atol=1e-12)
        np.testing.assert_allclose(vehicle.allocation @ s["rotor_forces"],
                                   np.concatenate([[s["thrust"]], s["moment"]]), atol=1e-12)


class TrackingTest(unittest.TestCase):
    def test_geometric_controller_tracks_and_feed_forward_helps(self):
        vehicle = ff.preset("crazyflie")
        traj, _ = ff.plan(np.array([[0, 0, 1], [1.5, 1, 1.5], [3, 0, 1]], float), [1.2, 1.2])
        with_ff = ff.track(vehicle, traj)
        without = ff.track(vehicle, traj, feed_forward=False)
        self.assertFalse(with_ff["diverged"])
        self.assertLess(with_ff["rms_position_error"], 0.05)
        self.assertLess(with_ff["rms_position_error"], without["rms_position_error"])
        err = np.linalg.norm(with_ff["position"] - np.stack(
            [with_ff["x_ref"], with_ff["y_ref"], with_ff["z_ref"]], axis=1), axis=1)
        np.testing.assert_allclose(err, with_ff["position_error"], atol=1e-15)


if __name__ == "__main__":
    unittest.main()
