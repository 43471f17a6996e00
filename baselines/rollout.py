"""Closed-loop runs of a baseline on the simulator, with the env's sampled-sensor model.

The controller sees the top end only (Remark 1): ``p, q, r`` and ``p', q', r'`` at ``s = l``
sampled every ``control_dt``; velocities and slope rates are backward differences of those
samples over ``control_dt`` (:func:`riser_gym.envs.costs.sample_rates`, the env's sensor
arithmetic; zero at the first sample: the runs start at rest), or the
simulator's exact values when ``exact_rates`` is set. The force is held for ``control_dt``.
"""

from __future__ import annotations

import time

import numpy as np

from baselines.base import BoundaryPolicy
from riser_gym.envs.costs import sample_rates
from riser_gym.simulator import RiserSimulator

__all__ = ["run_closed_loop"]


def run_closed_loop(
    sim: RiserSimulator,
    controller: BoundaryPolicy,
    duration: float,
    control_dt: float | None = None,
    force_limits: np.ndarray | None = None,
    exact_rates: bool = False,
    record_dt: float | None = None,
) -> dict[str, np.ndarray]:
    """Run ``controller`` on ``sim`` (from its current state) for ``duration`` seconds.

    Args:
        sim: the simulator; all its envs are driven (the controller sees a batch).
        controller: any :class:`BoundaryPolicy`, called through its physical-units ``force``.
        duration: simulated time [s], a whole multiple of ``control_dt``.
        control_dt: sampling and hold period [s], a whole multiple of ``sim.dt``;
            ``None`` is ``sim.dt`` (the paper study).
        force_limits: ``(3,)`` per-axis clip [N] (the env's actuator limits), or ``None``.
        exact_rates: use the simulator's exact top velocities and slope rates.
        record_dt: period [s] of the recorded displacement field; ``None`` records none.

    Returns:
        dict with ``t_control (K,)``, ``force (n, K, 3)`` [N] applied on
        ``[t_k, t_k + control_dt)``; ``mass_estimate (n, K + 1)`` and
        ``disturbance_bound_estimate (n, K + 1, 3)`` where the controller has them (the value
        before each step and the final one); ``t_field (J,)`` and ``displacement
        (n, J, 3, N + 1)`` where recorded; ``mean_square (n,)``, the time mean over the control
        samples of the node mean of ``p^2 + q^2 + r^2`` [m^2]; ``wall_s``.
    """
    control_dt = sim.dt if control_dt is None else float(control_dt)
    sim.steps_for(control_dt)  # checks that control_dt is a whole multiple of sim.dt
    n_control = round(duration / control_dt)
    if abs(n_control * control_dt - duration) > 1e-9 * max(1.0, duration):
        raise ValueError(f"duration must be a whole multiple of control_dt={control_dt}, got {duration}")
    record_every = None
    if record_dt is not None:
        record_every = round(record_dt / control_dt)
        if record_every < 1 or abs(record_every * control_dt - record_dt) > 1e-9:
            raise ValueError(f"record_dt must be a whole multiple of control_dt={control_dt}, got {record_dt}")
    n = sim.num_envs
    controller.reset(num_envs=n)
    adaptive = hasattr(controller, "mass_estimate")
    forces = np.zeros((n, n_control, 3))
    masses = np.zeros((n, n_control + 1))
    bounds = np.zeros((n, n_control + 1, 3))
    fields, t_field = [], []
    square_sum = np.zeros(n)
    prev_disp, prev_slope = sim.top_displacement, sim.top_slope
    start = time.perf_counter()
    for k in range(n_control):
        disp, slope = sim.top_displacement, sim.top_slope
        if exact_rates:
            vel, slope_rate = sim.top_velocity, sim.top_slope_rate
        else:
            vel, slope_rate = sample_rates(disp, prev_disp, control_dt), sample_rates(slope, prev_slope, control_dt)
        prev_disp, prev_slope = disp, slope
        if record_every is not None and k % record_every == 0:
            fields.append(sim.displacement.copy())
            t_field.append(k * control_dt)
        square_sum += np.mean(np.sum(sim.displacement**2, axis=1), axis=1)
        if adaptive:
            masses[:, k] = controller.mass_estimate
            bounds[:, k] = controller.disturbance_bound_estimate
        measurements = {"displacement": disp, "slope": slope, "velocity": vel, "slope_rate": slope_rate}
        # a diverged env is frozen by the simulator; keep the batch going on the others
        measurements = {
            key: np.nan_to_num(value, nan=0.0, posinf=0.0, neginf=0.0) for key, value in measurements.items()
        }
        force = controller.force(measurements, control_dt)
        if force_limits is not None:
            force = np.clip(force, -force_limits, force_limits)
        forces[:, k] = force
        sim.advance(force, control_dt)
    if record_every is not None and n_control % record_every == 0:
        fields.append(sim.displacement.copy())
        t_field.append(n_control * control_dt)
    result = {
        "t_control": np.arange(n_control) * control_dt,
        "force": forces,
        "mean_square": np.where(sim.finite, square_sum / n_control, np.inf),
        "finite": sim.finite,
        "wall_s": time.perf_counter() - start,
    }
    if adaptive:
        masses[:, -1] = controller.mass_estimate
        bounds[:, -1] = controller.disturbance_bound_estimate
        result["mass_estimate"] = masses
        result["disturbance_bound_estimate"] = bounds
    if fields:
        result["t_field"] = np.array(t_field)
        result["displacement"] = np.stack(fields, axis=1)
    return result
