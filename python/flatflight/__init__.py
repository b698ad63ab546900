"""flatflight: plan and fly aggressive quadrotor trajectories (the C++ library, from numpy).

Conventions: world frame z up, SI units (m, s, kg, N), radians, body rates in the body
frame, R_WB maps body to world, quaternions are (w, x, y, z). Arrays are float64; a batch
argument of n samples is (n, ...) and a single sample drops the leading axis. Bad input
raises flatflight.InputError (a ValueError whose message names the field), a singular point
of the flatness map raises flatflight.SingularityError (a RuntimeError).

Everything numerical is the compiled extension flatflight._core, one binding source per
library module (python/src/bind_<module>.cpp); this file only re-exports it and adds a few
conveniences written in terms of it.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _core
from ._core import *  # noqa: F401,F403  (the extension's public names; see _core.pyi)
from ._core import __version__

__all__ = [name for name in dir(_core) if not name.startswith("_")] + [
    "__version__",
    "vehicle",
    "preset",
    "track",
    "simulate_open_loop",
]


def vehicle(name: str = "crazyflie", **overrides: Any) -> _core.Vehicle:
    """A validated Vehicle from a preset (crazyflie, hummingbird, plus, pico), with any of
    VehicleParams' fields overridden by keyword (mass=0.035, inertia=..., ...).

    ValueError names the field: an unknown preset ("vehicle"), an unknown keyword, or a
    value the vehicle refuses (e.g. "mass").
    """
    params = _core.preset_params(name)
    for key, value in overrides.items():
        if key.startswith("_") or not hasattr(params, key):
            raise _core.InputError(f"{key}: not a vehicle parameter")
        setattr(params, key, value)
    return _core.Vehicle(params)


def preset(name: str) -> _core.Vehicle:
    """The preset vehicle `name` (same as vehicle(name))."""
    return vehicle(name)


def track(
    vehicle: _core.Vehicle, trajectory: _core.Trajectory, **settings: Any
) -> Dict[str, Any]:
    """Fly `trajectory` with fly(vehicle, trajectory, **settings) and return its log as a
    dict of numpy columns (Log.to_dict) plus rms_position_error, max_position_error,
    final_position_error (m), max_tilt (rad), feasible, diverged and message.

    Kept from the first module; new code can call fly() and read FlightResult directly.
    """
    result = _core.fly(vehicle, trajectory, **settings)
    out: Dict[str, Any] = result.log.to_dict()
    m = result.metrics
    out.update(
        rms_position_error=m.rms_position_error,
        max_position_error=m.max_position_error,
        final_position_error=m.final_position_error,
        max_tilt=m.max_tilt,
        feasible=result.feasibility.feasible,
        diverged=result.diverged,
        message=result.simulation.message,
    )
    return out


def simulate_open_loop(
    vehicle: _core.Vehicle,
    rotor_speeds: Sequence[float],
    duration: float,
    physics_dt: float = 1e-4,
    log_rate: float = 100.0,
    initial_velocity: Optional[Sequence[float]] = None,
    initial_omega: Optional[Sequence[float]] = None,
) -> Dict[str, Any]:
    """Rotor speeds (rad/s) held from t = 0, the vehicle level at the origin with the given
    initial velocity (m/s, world) and body rate (rad/s, body): the log as a dict of numpy
    columns plus diverged and message. Kept from the first module."""
    state = _core.hover_state(vehicle, [0.0, 0.0, 0.0])
    state.rotor_speeds = np.asarray(rotor_speeds, dtype=float)
    if initial_velocity is not None:
        state.velocity = np.asarray(initial_velocity, dtype=float)
    if initial_omega is not None:
        state.omega_B = np.asarray(initial_omega, dtype=float)
    agent = _core.Agent(
        vehicle,
        controller=_core.RotorSpeedHold(vehicle, np.asarray(rotor_speeds, dtype=float)),
        initial=state,
        control_rate=1.0 / physics_dt,
    )
    result = _core.simulate([agent], duration=duration, physics_dt=physics_dt, log_rate=log_rate)
    out: Dict[str, Any] = result.logs[0].to_dict()
    out.update(diverged=result.diverged, message=result.message)
    return out

