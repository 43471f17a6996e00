"""LQG on the v2 VIV cost: the vibration about the mean shape (``lqg_vibration``).

The v2 VIV tasks charge ``w_x (1/l) int |x - x(l) s / l - x_bow|^2 ds`` (the displacement off the
chord, less the mean drag's static bow; :mod:`riser_gym.envs.costs`), not the displacement from
rest that LQG's LQR weighs. A design for that cost keeps LQG's Kalman filter (and
:class:`baselines.aware.LQGVIVController`'s static load, the wake current's mean drag) and
replaces the LQR's weighted output: per axis, with ``xi = [x (2N), a_prev, d_v, d_f]``,

    y = Pi x_disp - Pi x_s d_f,      Pi = I - chord e_N',    x_s = ((I - A)^-1 g)_disp,

``chord_j = j / N`` (nodes 1..N), ``x_s`` the linear model's static response to one unit of the
drag state (its bow off the chord is ``Pi x_s``; the vessel force's static response is a chord,
which ``Pi`` removes), and the stage cost ``y+' W y+ + w_u a^2 + w_du (a - a_prev)^2`` on the
output at the period's end, ``y+ = C (F xi + G a)``: the discrete Riccati equation of
:func:`lqr_on_output_cost`. With ``Pi = I`` and no bow it is :func:`baselines.lqg.lqr_on_env_cost`
(tested). On a task charging from rest the controller is :class:`~baselines.aware.LQGVIVController`.

The top force moves the riser's bending modes only through the vessel: a riser mode's top
participation (its top displacement over its largest) is 0.016 for the second mode and falls as
``1 / n`` (``python -m results.studies.mechanism.participation``), so the design's gains on the
bending modes are small; what it buys over zero control is measured in docs/suite.md.
"""

from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np

from baselines.aware import LQGVIVController, _viv_designs
from baselines.base import env_config
from baselines.lqg import _designs, check_stabilising, without_rate_term
from riser_gym.linear import linearize
from riser_gym.params import RiserParams

__all__ = ["LQGVibrationController", "lqr_on_output_cost", "vibration_designs", "vibration_output"]


def vibration_output(F: np.ndarray, n_x: int, n_d: int) -> np.ndarray:
    """``C`` ``(N, n_xi)``: the vibration about the mean shape of the nodes 1..N from ``xi`` (module
    docstring), for the augmented dynamics ``F`` of an axis with ``n_x = 2N`` plant states and
    ``n_d`` disturbance states (the last, where ``n_d > 1``, the static drag)."""
    n = n_x // 2
    chord = np.arange(1, n + 1) / n
    projection = np.eye(n) - np.outer(chord, np.eye(n)[-1])
    C = np.zeros((n, len(F)))
    C[:, :n] = projection
    if n_d > 1:
        drag = n_x + 1 + n_d - 1
        static = np.linalg.solve(np.eye(n_x) - F[:n_x, :n_x], F[:n_x, drag])
        C[:, drag] = -projection @ static[:n]
    return C


def lqr_on_output_cost(F, G, C, W, previous, w_effort, w_du):
    """The LQR of ``y+' diag(W) y+ + w_effort a^2 + w_du (a - a_prev)^2``, ``y+ = C (F xi + G a)``,
    on ``xi+ = F xi + G a`` (``xi[previous]`` the previous command). Returns ``(P, K, K0, Q, N, R)``
    as :func:`baselines.lqg.lqr_on_env_cost`."""
    from scipy.linalg import solve_discrete_are

    CF, CG = C @ F, C @ G
    prev = np.zeros(len(F))
    prev[previous] = 1.0
    Q = CF.T @ (W[:, None] * CF) + w_du * np.outer(prev, prev)
    N = CF.T @ (W * CG) - w_du * prev
    R = float(CG @ (W * CG) + w_effort + w_du)
    P = solve_discrete_are(F, G[:, None], Q, np.array([[R]]), s=N[:, None])
    P = 0.5 * (P + P.T)
    K = (G @ P @ F + N) / (R + G @ P @ G)
    _, N0, R0 = without_rate_term(Q, N, R, previous)
    K0 = (G @ P @ F + N0) / (R0 + G @ P @ G)
    return P, K, K0, Q, N, R


@functools.lru_cache(maxsize=16)
def vibration_designs(n_elements, control_dt, limits, weights, sensor_noise, design, randomization, current=None):
    """LQG's axes (with the wake current's drag as the static load where ``current`` is given,
    :func:`baselines.aware._viv_designs`) with the LQR of the vibration cost (module docstring)."""
    key = (n_elements, control_dt, limits, weights, sensor_noise, design, randomization)
    base = _designs(*key) if current is None else _viv_designs(*key, current)
    models = linearize(RiserParams(), n_elements, control_dt)
    out = []
    for i, a in enumerate(base):
        C = vibration_output(a.F, a.n_x, a.n_d)
        W = weights[0] * models[i].weights
        P, K, K0, Q, N, R = lqr_on_output_cost(a.F, a.G, C, W, a.n_x, weights[1] * design.effort_scale[i], weights[2])
        out.append(replace(a, K=K, K0=K0, P=P, Q=Q, N=N, R=R))
    return check_stabilising(out, "vibration-cost LQG design", f"{design} and the current {current}")


class LQGVibrationController(LQGVIVController):
    """:class:`~baselines.aware.LQGVIVController` whose LQR weighs the vibration about the mean
    shape (module docstring) where the env charges it (``displacement_reference="mean_shape"``).

    Args:
        about_mean_shape: design for the vibration cost (``from_env``: the env's
            ``displacement_reference == "mean_shape"``); ``False``: exactly ``LQGVIVController``.
        Others: see :class:`~baselines.aware.LQGVIVController`.
    """

    def __init__(self, about_mean_shape: bool = False, **kwargs) -> None:
        super().__init__(**kwargs)
        self.about_mean_shape = bool(about_mean_shape)
        if self.about_mean_shape:
            self.axes = vibration_designs(*self.design_key, self.current)

    @property
    def current(self):
        """The ``(profile, speeds, step fractions)`` of the design's static load (``None``: LQG's)."""
        viv = self.viv
        if viv is None:
            return None
        return (viv.profile, tuple(map(float, viv.speed)), tuple(map(float, viv.step_fraction)))

    @classmethod
    def from_env(cls, env, **kwargs):
        kwargs.setdefault("about_mean_shape", env_config(env).displacement_reference == "mean_shape")
        return super().from_env(env, **kwargs)

    def __repr__(self) -> str:
        return f"LQGVibrationController({self.viv}, about_mean_shape={self.about_mean_shape}, {self.design})"
