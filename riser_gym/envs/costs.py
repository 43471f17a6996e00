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
  + w_du |a - a_prev|^2``; on a task charging the vibration about the mean shape
  (``displacement_reference="mean_shape"``, the v2 VIV tasks) ``x`` is replaced by
  :func:`vibration`, ``x - x(l) s / l - x_bow``.

**The vibration about the mean shape (the v2 VIV cost).** VIV suppression is for fatigue: the
riser's bending stress ranges, which DNV-RP-F204 (Riser fatigue, sec. 4-5: VIV fatigue damage from
the stress range ``2 E (D / 2) kappa`` of each excited mode's curvature ``kappa``) computes from the
vibration about the mean configuration; the mean drag's static offset is a separate strength and
offset limit (DNV-RP-C205 for the loads). So the charged displacement is what bends the riser and
varies in time:

* the chord ``x(l, t) s / l`` (the straight line from the seabed pin to the top) is taken out: a
  rigid rotation about the pin bends nothing, and a constant top force only adds a chord to the
  static shape (for the tensioned string exactly; the bending stiffness's boundary layer,
  ``sqrt(EI / T)`` = 0.2 m, is below one element);
* the static bow ``x_bow(s)`` of the episode's mean drag off its chord is taken out: the shape
  the riser settles to under the drawn current's mean drag, with the ends on the chord
  (:func:`static_bow`, the simulator's own discrete tension and bending forces, linear; computed
  at reset from the drawn current and plant, so nothing of the future is used).

Displacement rather than curvature is charged: for one mode the two are proportional (curvature
``(n pi / l)^2`` times the amplitude on a string), the displacement keeps the cost's scale and
weights those of the v1 tasks, and the locked modes of the v2 levels are one or two (the second
and third), so their curvature ranking is their displacement ranking.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "TaskArithmetic",
    "effort_cost",
    "mean_square",
    "rate_cost",
    "sample_rates",
    "static_bow",
    "top_slope",
    "vibration",
]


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


def vibration(x, chord, reference):
    """``x - x(l) chord - reference``: the displacement about the mean shape of a field ``x``
    ``(n, 3, N + 1)``, with ``chord`` ``(N + 1,)`` (``s / l``) and ``reference`` ``(n, 3, N + 1)``
    (the static bow, :func:`static_bow`); both zero: ``x``."""
    return x - x[:, :, -1:] * chord - reference


def static_bow(nodal_force: np.ndarray, tension: float, bending_stiffness: float, h: float) -> np.ndarray:
    """The static bow ``(N + 1,)`` [m] off its chord under the nodal forces ``(N + 1,)`` [N] along
    one axis: ``b`` with ``b_0 = b_N = 0`` and, at every interior node, the simulator's linear
    internal forces balancing the load,

        T (b_{k+1} - 2 b_k + b_{k-1}) / h - (m_{k-1} - 2 m_k + m_{k+1}) / h + F_k = 0,
        m_i = EI (b_{i+1} - 2 b_i + b_{i-1}) / h^2   (m_0 = m_N = 0: the pinned and moment-free ends),

    (:func:`riser_gym._kernel._forces` linearised at rest). The static shape under the same load
    and any constant top force is this bow plus a chord; the end nodes' forces do not enter."""
    force = np.asarray(nodal_force, dtype=float)
    n = len(force) - 1
    nodes = np.arange(n + 1)
    second = np.zeros((n + 1, n + 1))  # (D x)_i = x_{i+1} - 2 x_i + x_{i-1} on the interior nodes
    for i in range(1, n):
        second[i, i - 1 : i + 2] = (1.0, -2.0, 1.0)
    moments = bending_stiffness / h**2 * second  # m = M x; m_0 = m_N = 0 (rows 0 and N are zero)
    bend = np.zeros((n + 1, n + 1))  # (m_{k-1} - 2 m_k + m_{k+1}) with m_{N+1} = 0
    for k in range(1, n + 1):
        bend[k, k - 1] = 1.0
        bend[k, k] = -2.0
        if k < n:
            bend[k, k + 1] = 1.0
    stiffness = tension / h * second - (bend @ moments) / h
    inner = nodes[1:n]
    bow = np.zeros(n + 1)
    bow[inner] = np.linalg.solve(-stiffness[np.ix_(inner, inner)], force[inner])
    return bow
