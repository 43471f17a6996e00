"""The task's sensor and cost arithmetic, public and written once for any array type.

Each function uses arithmetic operators and positional ``sum`` only, so that it runs on numpy
arrays and on torch tensors alike (the differentiable torch task of :mod:`agents.apg`, the
closed-loop runs of :mod:`baselines.rollout`). :class:`TaskArithmetic` holds the constants a
:class:`riser_gym.envs.task.TaskConfig` fixes. The env computes the same quantities in one fused
numba loop per step (:mod:`riser_gym.envs._boundary`, where a division is a multiplication by
the reciprocal: the same numbers to the last bit or two; a test checks the torch task against
the env). The quantities, for a field ``x`` of shape ``(n, 3, N + 1)`` (the nodes last, ``s = l``
at the end):

* the top sample: the displacement ``x(l)`` and the slope ``x'(l)``, a second-order one-sided
  difference ``(3 x_N - 4 x_{N-1} + x_{N-2}) / (2 h)``, plus the sensors' noise;
* its rates: backward differences of the samples over the control period;
* the observation: ``(sample, rates)`` times the inverse observation scales, clipped to
  ``[-OBSERVATION_BOUND, OBSERVATION_BOUND]``;
* the cost of a period: ``w_x (1/l) int |x|^2 ds`` (trapezoidal over the nodes) ``+ w_u |a|^2
  + w_du |a - a_prev|^2``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TaskArithmetic", "effort_cost", "mean_square", "rate_cost", "sample_rates", "top_slope"]


@dataclass(frozen=True)
class TaskArithmetic:
    """The constants of a task's sensors and cost (numpy arrays)."""

    inverse_scales: np.ndarray  # (12,): displacement, slope, velocity, slope rate
    noise_std: np.ndarray  # (6,): displacement and slope noise, per axis
    node_weights: np.ndarray  # (N + 1,): trapezoidal weights of (1/l) int ds
    cost_weights: np.ndarray  # (3,): w_x, w_u, w_du
    control_dt: float

    @classmethod
    def of(cls, config) -> TaskArithmetic:
        """The constants of a :class:`riser_gym.envs.task.TaskConfig`."""
        node_weights = np.full(config.n_elements + 1, 1.0 / config.n_elements)
        node_weights[[0, -1]] *= 0.5
        return cls(
            inverse_scales=1.0 / config.scales.vector(),
            noise_std=np.repeat([config.displacement_noise, config.slope_noise], 3),
            node_weights=node_weights,
            cost_weights=np.array([config.displacement_weight, config.effort_weight, config.rate_weight]),
            control_dt=float(config.control_dt),
        )


def top_slope(x, h: float):
    """``x'(l)`` ``(n, 3)`` of a field ``x`` ``(n, 3, N + 1)`` with node spacing ``h``."""
    return (3.0 * x[:, :, -1] - 4.0 * x[:, :, -2] + x[:, :, -3]) / (2.0 * h)


def sample_rates(sample, previous, control_dt: float):
    """Backward differences of the top samples over the control period."""
    return (sample - previous) / control_dt


def mean_square(x, node_weights):
    """``(1/l) int (p^2 + q^2 + r^2) ds`` per env, trapezoidal over the nodes."""
    return ((x**2).sum(1) * node_weights).sum(1)


def effort_cost(action, weight: float):
    """``w_u |a|^2`` per env."""
    return weight * (action**2).sum(1)


def rate_cost(action, previous_action, weight: float):
    """``w_du |a - a_prev|^2`` per env."""
    return weight * ((action - previous_action) ** 2).sum(1)
