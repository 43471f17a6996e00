"""LQG on the linearised riser: a Kalman filter on the top-end samples, LQR on the env's own cost.

**Model.** :func:`riser_gym.linear.linearize`: the project's discrete scheme linearised at rest
(nominal plant) over one control period, the full finite-difference state, axis by axis (at
rest ``p``, ``q`` and ``r`` are decoupled; ``p`` and ``q`` alike):

    x+ = A x + b_a a + b_a d_v + g d_f

``a`` the action on that axis (the force divided by its limit), ``d_v`` the constant part of
the vessel disturbance (in the same units), ``d_f`` the static drag of the current (a multiple
of the nominal 1 m/s drag profile along the axis; none on ``r``).

**Cost.** Exactly the env's reward, axis by axis: ``w_x`` times the trapezoid-weighted mean
square of the displacement at the *end* of the period, plus ``w_u a^2`` and ``w_du (a -
a_prev)^2`` through the previous action kept as a state. In the augmented state
``xi = [x, a_prev, d]`` this is a stage cost with a cross term,

    l(xi, a) = xi' Q xi + 2 xi' N a + a' R a,

and the gain ``a = -K xi`` comes from the discrete Riccati equation (``scipy.linalg.
solve_discrete_are``). The disturbance states enter the Riccati equation as decaying by
``disturbance_decay`` per period (they are uncontrollable, so a Riccati solution needs them
stable); for a decay time far beyond the closed loop's this is the optimal feedforward on a
constant load, which removes the static offset (offset-free). An episode's first step has no
rate term, so its gain is the one-step minimiser without it (``K0``). ``effort_scale`` multiplies
``w_u`` in the design only (a knob against saturating the heave actuator, 2 MN).

**Estimator.** A Kalman filter per axis on the two sampled signals of that axis, the top
displacement and the top slope (the observation's rates are backward differences of those
samples and carry no other information, so the filter uses the samples). State ``[x, d_v,
d_f]``, disturbances as random walks. Noise: the env's sensor noise (with small floors for the
noise-free nominal task), process noise as an unmodelled force on the vessel and an unmodelled
distributed load (what the vessel sinusoids, the vortex-shedding lift and a randomised plant
look like to the nominal model) plus the random walks; the levels are the preset's, chosen on
training seeds (:mod:`baselines.tune_lqg`). The prior is the random task's distribution of
initial shapes (:class:`riser_gym.envs.DomainRandomization`: the top offset and the higher
modes, at rest) and disturbances; the nominal task is one member of it. The filter's gain is
time-varying from that prior (the Riccati recursion, the same for every episode) and constant
once it has converged; the applied (clipped) action drives its prediction.

``scipy`` is a runtime dependency for this module alone (the Riccati solver); nothing else in the
package imports it.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np

from baselines.base import BoundaryPolicy, check_non_negative, check_positive, env_config
from baselines.classical import task_preset
from riser_gym import modes
from riser_gym.checks import check_integer
from riser_gym.linear import AxisModel, linearize
from riser_gym.measurements import ForceLimits, ObservationScales
from riser_gym.params import RiserParams

if TYPE_CHECKING:  # the env package (and its numba kernels) is imported only when used
    from riser_gym.envs.randomization import DomainRandomization

__all__ = [
    "LQG_PRESETS",
    "AxisDesign",
    "LQGController",
    "LQGDesign",
    "design_axis",
    "kalman_gains",
    "lq_optimal_cost",
    "lqr_on_env_cost",
    "without_rate_term",
]

#: Floors of the measurement noise the filter assumes [m, rad]: the nominal task's sensors are
#: noise-free, and a filter that trusts a sample exactly is singular.
NOISE_FLOOR = (1e-4, 1e-6)
#: Prior standard deviation of the initial velocity [m/s] (the tasks start at rest).
VELOCITY_PRIOR = 1e-6
#: The time-varying Kalman gain is kept until it is within this (relative) of its limit, or for
#: at most one registered episode (the gains of the slow, lightly damped modes converge over
#: thousands of steps; past the episode the steady gain is as good).
GAIN_TOLERANCE = 1e-6
MAX_GAIN_STEPS = 1000


@dataclass(frozen=True)
class LQGDesign:
    """The knobs of the design (everything else is the env's model and cost).

    Attributes:
        effort_scale: multiplies the env's effort weight ``w_u`` in the Riccati design, per
            axis ``(p, q, r)`` (1: the env's cost exactly).
        force_noise: standard deviation [N] of the unmodelled force on the vessel, per period.
        load_noise: standard deviation of the unmodelled distributed load, per period, in units
            of the nominal current's drag profile.
        vessel_walk: standard deviation per period of the random walk of the constant vessel
            force [N].
        drag_walk: standard deviation per period of the random walk of the static drag
            (units of the nominal drag).
        disturbance_decay: per-period decay of the disturbance states in the Riccati design, in
            ``(0, 1)``.
    """

    effort_scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    force_noise: float = 2e4
    load_noise: float = 0.05
    vessel_walk: float = 1e2
    drag_walk: float = 1e-3
    disturbance_decay: float = 0.999

    def __post_init__(self) -> None:
        scale = tuple(self.effort_scale) if isinstance(self.effort_scale, (list, tuple)) else ()
        if len(scale) != 3:
            raise ValueError(f"LQGDesign.effort_scale must be three numbers (p, q, r), got {self.effort_scale!r}")
        object.__setattr__(self, "effort_scale", tuple(check_positive("LQGDesign", "effort_scale", v) for v in scale))
        for name in ("force_noise", "load_noise", "vessel_walk", "drag_walk"):
            object.__setattr__(self, name, check_non_negative("LQGDesign", name, getattr(self, name)))
        decay = check_positive("LQGDesign", "disturbance_decay", self.disturbance_decay)
        if decay >= 1.0:
            raise ValueError(f"LQGDesign.disturbance_decay must be in (0, 1), got {self.disturbance_decay!r}")


#: Per task preset (:func:`baselines.classical.task_preset`), from ``python -m baselines.tune_lqg``
#: on training seeds (logs in ``results/tuning/``; docs/baselines.md). The search kept the
#: defaults on the nominal task (53.03; no knob moved it by 0.01 %) and lowered the distributed
#: load noise on the random one (17.60 -> 17.44 on seeds 0-15); the effort scale stays 1 on both,
#: i.e. the design's cost is exactly the env's.
LQG_PRESETS = {
    "nominal": LQGDesign(),
    "random": LQGDesign(load_noise=0.01),
}


@dataclass(frozen=True)
class AxisDesign:
    """The LQR gains and the Kalman filter of one axis.

    ``xi = [x (2N), a_prev, d (n_d)]`` for the LQR; ``z = [x (2N), d (n_d)]`` for the filter.
    """

    axis: str
    K: np.ndarray  # (n_xi,) a = -K xi
    K0: np.ndarray  # (n_xi,) the first step's gain (no rate term)
    P: np.ndarray  # (n_xi, n_xi) Riccati solution: the cost to go is xi' P xi
    F: np.ndarray  # (n_xi, n_xi), G (n_xi,): the augmented dynamics of the design
    G: np.ndarray
    Q: np.ndarray  # stage cost xi' Q xi + 2 xi' N a + R a^2
    N: np.ndarray
    R: float
    Az: np.ndarray  # (n_z, n_z), Bz (n_z,), Cz (2, n_z): the filter's model
    Bz: np.ndarray
    Cz: np.ndarray
    process_cov: np.ndarray  # (n_z, n_z)
    noise_cov: np.ndarray  # (2, 2)
    gains: np.ndarray  # (T, n_z, 2) time-varying Kalman gains; the last is the steady one
    steady_cov: np.ndarray  # (n_z, n_z) steady a-posteriori error covariance
    prior_mean: np.ndarray  # (n_z,)
    n_x: int
    n_d: int

    @property
    def closed_loop_radius(self) -> float:
        """Spectral radius of the plant under ``a = -K xi`` (disturbance states left out)."""
        n = self.n_x + 1
        closed = self.F[:n, :n] - np.outer(self.G[:n], self.K[:n])
        return float(np.abs(np.linalg.eigvals(closed)).max())

    @property
    def estimator_radius(self) -> float:
        """Spectral radius of the steady filter's error dynamics ``(I - L C) A``."""
        gain = self.gains[-1]
        error = (np.eye(len(self.Az)) - gain @ self.Cz) @ self.Az
        return float(np.abs(np.linalg.eigvals(error)).max())


def without_rate_term(Q: np.ndarray, N: np.ndarray, R: float, previous: int):
    """The stage cost ``(Q, N, R)`` of an episode's first step, which has no rate term: the rate
    weight is ``Q[previous, previous]`` (the previous action enters the stage cost only there)."""
    rate = np.zeros(len(Q))
    rate[previous] = 1.0
    w = Q[previous, previous]
    return Q - w * np.outer(rate, rate), N + w * rate, R - w


def lq_optimal_cost(axes, displacement: np.ndarray, steps: int = 1000) -> float:
    """The least cost of ``steps`` control periods from ``displacement`` ``(3, N + 1)`` at rest,
    over every policy, on the linear model without loads and without actuator limits (the
    finite-horizon Riccati recursion of the env's cost, the first step without a rate term).

    A ceiling for the nominal task: the true plant adds the loads' cost, the limits and the
    sensors' partial view, so no policy, learned or designed, should score much below it."""
    total = 0.0
    for i, a in enumerate(axes):
        F, G, Q, N, R = a.F, a.G, a.Q, a.N, a.R
        P = np.zeros_like(F)
        for k in range(steps - 1, -1, -1):
            if k == 0:
                Q, N, R = without_rate_term(Q, N, R, a.n_x)
            cross = G @ P @ F + N
            P = Q + F.T @ P @ F - np.outer(cross, cross) / (R + G @ P @ G)
            P = 0.5 * (P + P.T)
        xi = np.zeros(len(F))
        xi[: a.n_x // 2] = displacement[i, 1:]
        total += float(xi @ P @ xi)
    return total


def kalman_gains(A, C, Q, R, prior_cov, tolerance=GAIN_TOLERANCE, max_steps=MAX_GAIN_STEPS):
    """Time-varying Kalman gains ``L_k`` (measurement update ``z += L_k (y - C z)`` at step k)
    from the prior covariance, until they converge; and the steady a-posteriori covariance.

    Returns ``(gains (T, n, m), posterior covariance (n, n))``, the last gain the steady one.
    """
    from scipy.linalg import solve_discrete_are

    predicted = solve_discrete_are(A.T, C.T, Q, R)  # steady a-priori covariance
    steady_gain = np.linalg.solve(C @ predicted @ C.T + R, C @ predicted).T
    steady_post = predicted - steady_gain @ C @ predicted
    gains = []
    cov = prior_cov
    for _ in range(max_steps):
        gain = np.linalg.solve(C @ cov @ C.T + R, C @ cov).T
        gains.append(gain)
        if np.abs(gain - steady_gain).max() <= tolerance * np.abs(steady_gain).max():
            break
        post = cov - gain @ C @ cov
        cov = A @ post @ A.T + Q
        cov = 0.5 * (cov + cov.T)
    gains.append(steady_gain)
    return np.array(gains), 0.5 * (steady_post + steady_post.T)


def lqr_on_env_cost(F, G, n_x, W, previous, w_effort, w_du):
    """The LQR of the env's cost on the augmented dynamics ``xi+ = F xi + G a``.

    The plant state is ``xi[:n_x]`` (its displacement weighted by ``W`` ``(n_x,)`` at the
    *end* of the period, ``x+ = F[:n_x] xi + G[:n_x] a``), ``xi[previous]`` the previous
    command (the rate term ``w_du (a - a_prev)^2``), ``w_effort a^2`` the effort term.

    Returns ``(P, K, K0, Q, N, R)``: the Riccati solution, the gain ``a = -K xi``, the first
    step's gain (no rate term) and the stage cost ``xi' Q xi + 2 xi' N a + R a^2``.
    """
    from scipy.linalg import solve_discrete_are

    Fx, bx = F[:n_x], G[:n_x]
    prev = np.zeros(len(F))
    prev[previous] = 1.0
    Q = Fx.T @ (W[:, None] * Fx) + w_du * np.outer(prev, prev)
    N = Fx.T @ (W * bx) - w_du * prev
    R = float(bx @ (W * bx) + w_effort + w_du)
    P = solve_discrete_are(F, G[:, None], Q, np.array([[R]]), s=N[:, None])
    P = 0.5 * (P + P.T)
    K = (G @ P @ F + N) / (R + G @ P @ G)
    _, N0, R0 = without_rate_term(Q, N, R, previous)  # the first step
    K0 = (G @ P @ F + N0) / (R0 + G @ P @ G)
    return P, K, K0, Q, N, R


def design_axis(
    model: AxisModel,
    limit: float,
    weights: tuple[float, float, float],
    design: LQGDesign,
    effort_scale: float,
    sensor_noise: tuple[float, float],
    prior_x: tuple[np.ndarray, np.ndarray],
    prior_d: tuple[np.ndarray, np.ndarray],
    extra_process: np.ndarray | None = None,
    lqr_dynamics: tuple[np.ndarray, np.ndarray] | None = None,
) -> AxisDesign:
    """The LQR gain and the Kalman filter of one axis (module docstring).

    For a model whose state has more than the riser's (:func:`riser_gym.linear.
    linearize_wake_axis`): ``extra_process`` ``(n_x, n_x)`` is added to the filter's process
    covariance of the plant state, and ``lqr_dynamics`` ``(A, b)`` replaces the model's in the
    LQR alone (the filter keeps the model's)."""
    w_x, w_u, w_du = weights
    n_x = 2 * model.n_nodes
    b = model.b * limit  # per unit action
    columns = [b] + ([model.g] if np.any(model.g) else [])
    E = np.stack(columns, axis=1)  # (n_x, n_d): d_v in action units, d_f in nominal drags
    n_d = E.shape[1]
    n_xi = n_x + 1 + n_d
    # augmented dynamics xi+ = F xi + G a
    A_lqr, b_lqr = (model.A, b) if lqr_dynamics is None else (lqr_dynamics[0], lqr_dynamics[1] * limit)
    F = np.zeros((n_xi, n_xi))
    F[:n_x, :n_x] = A_lqr
    F[:n_x, n_x + 1 :] = np.stack([b_lqr] + columns[1:], axis=1)
    F[n_x + 1 :, n_x + 1 :] = design.disturbance_decay * np.eye(n_d)
    G = np.zeros(n_xi)
    G[:n_x] = b_lqr
    G[n_x] = 1.0
    W = np.zeros(n_x)
    W[: model.n_nodes] = w_x * model.weights
    P, K, K0, Q, N, R = lqr_on_env_cost(F, G, n_x, W, n_x, w_u * effort_scale, w_du)

    # the filter: z = [x, d], random-walk disturbances
    Az = np.zeros((n_x + n_d, n_x + n_d))
    Az[:n_x, :n_x] = model.A
    Az[:n_x, n_x:] = E
    Az[n_x:, n_x:] = np.eye(n_d)
    Bz = np.concatenate([b, np.zeros(n_d)])
    Cz = np.concatenate([model.C, np.zeros((2, n_d))], axis=1)
    force_col = model.b * design.force_noise
    load_col = model.g * design.load_noise
    Qz = np.zeros_like(Az)
    Qz[:n_x, :n_x] = np.outer(force_col, force_col) + np.outer(load_col, load_col)
    Qz[:n_x, :n_x] += 1e-12 * np.eye(n_x)  # keeps the Riccati equation regular
    if extra_process is not None:
        Qz[:n_x, :n_x] += extra_process
    walks = [design.vessel_walk / limit] + ([design.drag_walk] if n_d > 1 else [])
    Qz[n_x:, n_x:] = np.diag(np.square(walks))
    noise = np.diag([max(sensor_noise[0], NOISE_FLOOR[0]) ** 2, max(sensor_noise[1], NOISE_FLOOR[1]) ** 2])
    prior_mean = np.concatenate([prior_x[0], prior_d[0][:n_d]])
    prior_cov = np.zeros_like(Az)
    prior_cov[:n_x, :n_x] = prior_x[1]
    prior_cov[n_x:, n_x:] = prior_d[1][:n_d, :n_d]
    gains, steady_cov = kalman_gains(Az, Cz, Qz, noise, prior_cov)
    return AxisDesign(
        axis=model.axis,
        K=K,
        K0=K0,
        P=P,
        F=F,
        G=G,
        Q=Q,
        N=N,
        R=R,
        Az=Az,
        Bz=Bz,
        Cz=Cz,
        process_cov=Qz,
        noise_cov=noise,
        gains=gains,
        steady_cov=steady_cov,
        prior_mean=prior_mean,
        n_x=n_x,
        n_d=n_d,
    )


def _initial_shape_prior(params: RiserParams, randomization: DomainRandomization, s: np.ndarray):
    """Mean and covariance of the initial state ``(2N,)`` of each axis under the random task's
    family of initial shapes: a uniform top offset times ``s / l`` plus uniform amplitudes of
    the higher modes (the riser at rest)."""
    line = s / params.l

    def variance(bounds):
        low, high = bounds
        return (high - low) ** 2 / 12.0, 0.5 * (low + high)

    n = len(s) - 1
    # (count, frequencies, mode shape, amplitude range) of the higher modes per axis
    transverse = (
        randomization.n_transverse_modes,
        modes.transverse_frequencies,
        modes.transverse_mode_shape,
        randomization.transverse_mode_amplitude,
    )
    axial = (
        randomization.n_axial_modes,
        modes.axial_frequencies,
        modes.axial_mode_shape,
        randomization.axial_mode_amplitude,
    )
    out = []
    for family in (transverse, transverse, axial):
        var, mean = variance(randomization.top_offset)
        shapes, shape_var, shape_mean = [line], [var], [mean]
        count, frequencies, mode_shape, amplitude = family
        if count > 1:
            var, mean = variance(amplitude)
            for w in frequencies(params, count)[1:]:
                shapes.append(mode_shape(params, w, s))
                shape_var.append(var)
                shape_mean.append(mean)
        basis = np.stack(shapes)[:, 1:]  # (k, N)
        cov = np.zeros((2 * n, 2 * n))
        cov[:n, :n] = basis.T @ (np.asarray(shape_var)[:, None] * basis) + 1e-10 * np.eye(n)
        cov[n:, n:] = VELOCITY_PRIOR**2 * np.eye(n)
        mean_x = np.concatenate([np.asarray(shape_mean) @ basis, np.zeros(n)])
        out.append((mean_x, cov))
    return out


def _disturbance_prior(randomization: DomainRandomization, limits: ForceLimits):
    """Mean and covariance of ``[d_v, d_f]`` per axis under the random task's draws: the vessel's
    mean force around the paper's (scaled uniformly), the drag of a current of uniform speed and
    heading (mean zero)."""
    from riser_gym.disturbances import resolve_vessel_disturbance

    vessel = resolve_vessel_disturbance("paper")
    low, high = randomization.disturbance_mean_scale
    u_low, u_high = randomization.current_speed
    fourth = (u_high**5 - u_low**5) / (5.0 * (u_high - u_low)) if u_high > u_low else u_low**4
    out = []
    for axis, limit in enumerate(limits.vector()):
        mean_force = vessel.axes[axis].mean / limit
        mean = np.array([mean_force * 0.5 * (low + high), 0.0])
        var = np.array([(mean_force * (high - low)) ** 2 / 12.0, 0.5 * fourth])  # E[U^4 cos^2]
        out.append((mean, np.diag(var + 1e-12)))
    return out


@functools.lru_cache(maxsize=32)
def _designs(
    n_elements: int,
    control_dt: float,
    limits: tuple[float, float, float],
    weights: tuple[float, float, float],
    sensor_noise: tuple[float, float],
    design: LQGDesign,
    randomization: DomainRandomization,
) -> tuple[AxisDesign, ...]:
    params = RiserParams()
    models = linearize(params, n_elements, control_dt)
    s = np.linspace(0.0, params.l, n_elements + 1)
    priors_x = _initial_shape_prior(params, randomization, s)
    priors_d = _disturbance_prior(randomization, ForceLimits(*limits))
    designs = design_axes(models, limits, weights, design, sensor_noise, priors_x, priors_d)
    return check_stabilising(designs, "LQG design", f"the weights {weights} and {design}")


def design_axes(models, limits, weights, design, sensor_noise, priors_x, priors_d, axes: int = 3, reuse_p: bool = True):
    """:func:`design_axis` of the first ``axes`` axes of ``models``, each with its limit, effort
    scale and priors. With ``reuse_p``, ``q`` is ``p``'s design renamed where their effort scales
    agree: at rest the two axes have the same model, cost and noise."""
    designs = []
    for axis in range(axes):
        if reuse_p and axis == 1 and design.effort_scale[1] == design.effort_scale[0]:
            designs.append(dataclasses.replace(designs[0], axis="q"))
            continue
        designs.append(
            design_axis(
                models[axis],
                limits[axis],
                weights,
                design,
                design.effort_scale[axis],
                sensor_noise,
                priors_x[axis],
                priors_d[axis],
            )
        )
    return designs


def check_stabilising(axes, what: str, knobs: str) -> tuple:
    """``axes`` as a tuple if each closes a stable loop, else a ``ValueError`` naming the axis,
    its closed-loop spectral radius and the ``knobs`` to check."""
    for axis in axes:
        if not axis.closed_loop_radius < 1.0:
            raise ValueError(
                f"{what} is not stabilising on axis {axis.axis} (closed-loop spectral radius "
                f"{axis.closed_loop_radius:.6g}); check {knobs}"
            )
    return tuple(axes)


class LQGController(BoundaryPolicy):
    """LQG on the linearised riser (module docstring): Kalman filter plus LQR on the env's cost.

    Args:
        design: the :class:`LQGDesign` knobs (default: the nominal preset; ``from_env`` picks
            the env's preset of :data:`LQG_PRESETS`).
        n_elements: the env's grid (the model is the scheme on that grid).
        weights: the env's cost weights ``(displacement, effort, rate)``.
        sensor_noise: the env's sensor noise ``(displacement [m], slope [rad])``.
        randomization: the random task's ranges, the filter's prior.
        scales, limits, control_dt: see :class:`baselines.base.BoundaryPolicy`.

    Readable state: :attr:`estimate`, the filter's ``(n, 3, 2N)`` state estimate (after the
    latest measurement and before the prediction), and :attr:`disturbance_estimate` ``(n, 3,
    2)``. They reset where ``episode_start`` is true and when the batch size changes.
    """

    def __init__(
        self,
        design: LQGDesign | None = None,
        n_elements: int = 100,
        weights: tuple[float, float, float] = (0.01, 0.1, 100.0),
        sensor_noise: tuple[float, float] = (0.0, 0.0),
        randomization: DomainRandomization | None = None,
        scales: ObservationScales | None = None,
        limits: ForceLimits | None = None,
        control_dt: float = 0.1,
    ) -> None:
        super().__init__(scales=scales, limits=limits, control_dt=control_dt)
        self.design = LQG_PRESETS["nominal"] if design is None else design
        if not isinstance(self.design, LQGDesign):
            raise ValueError(f"LQGController.design must be an LQGDesign, got {type(self.design).__name__}")
        check_integer("LQGController.n_elements", n_elements, 4)
        weights = tuple(weights)
        if len(weights) != 3:
            raise ValueError(f"LQGController.weights must be (displacement, effort, rate), got {weights!r}")
        self.weights = tuple(check_non_negative("LQGController", "weights", w) for w in weights)
        if self.weights[0] <= 0:
            raise ValueError("LQGController.weights: the displacement weight must be > 0 (else nothing to regulate)")
        noise = tuple(sensor_noise)
        if len(noise) != 2:
            raise ValueError(f"LQGController.sensor_noise must be (displacement, slope), got {sensor_noise!r}")
        self.sensor_noise = tuple(check_non_negative("LQGController", "sensor_noise", v) for v in noise)
        if randomization is None:
            from riser_gym.envs.randomization import DomainRandomization

            randomization = DomainRandomization()
        self.randomization = randomization
        self.n_elements = int(n_elements)
        self._posterior: dict[str, np.ndarray] = {}
        self.axes = _designs(*self.design_key)

    @property
    def design_key(self) -> tuple:
        """The arguments of the cached designs (:func:`_designs` and the scenario-aware designs of
        :mod:`baselines.aware`, which add their own): the grid, the control period, the limits,
        the cost weights, the sensor noise, the design knobs and the randomisation."""
        return (
            self.n_elements,
            self.control_dt,
            tuple(self.limits.vector()),
            self.weights,
            self.sensor_noise,
            self.design,
            self.randomization,
        )

    @classmethod
    def from_env(cls, env, **kwargs):
        """As :meth:`BoundaryPolicy.from_env`, with the env's grid, cost weights, sensor noise
        and randomisation ranges, and the design of its task preset (:data:`LQG_PRESETS`)."""
        config = env_config(env)
        kwargs.setdefault("design", LQG_PRESETS[task_preset(config)])
        kwargs.setdefault("n_elements", config.n_elements)
        kwargs.setdefault("weights", (config.displacement_weight, config.effort_weight, config.rate_weight))
        kwargs.setdefault("sensor_noise", (config.displacement_noise, config.slope_noise))
        kwargs.setdefault("randomization", config.randomization)
        return super().from_env(env, **kwargs)

    # ------------------------------------------------------------------ state
    def _initial_state(self, n: int) -> dict[str, np.ndarray]:
        state = {f"z_{a.axis}": np.tile(a.prior_mean, (n, 1)) for a in self.axes}
        state["previous_action"] = np.zeros((n, 3))
        state["step"] = np.zeros(n, dtype=np.int64)
        return state

    @property
    def estimate(self) -> np.ndarray:
        """The filter's plant-state estimate ``(n, 3, 2N)`` after the latest measurement."""
        return np.stack([self._posterior[a.axis][:, : a.n_x] for a in self.axes], axis=1)

    @property
    def disturbance_estimate(self) -> np.ndarray:
        """``(n, 3, 2)``: the constant vessel force [N] and the static drag (nominal drags; 0 on r)."""
        out = np.zeros((self._num_envs, 3, 2))
        for i, a in enumerate(self.axes):
            d = self._posterior[a.axis][:, a.n_x :]
            out[:, i, 0] = d[:, 0] * self.limits.vector()[i]
            if a.n_d > 1:
                out[:, i, 1] = d[:, 1]
        return out

    def filter_update(self, m: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The measurement update of every axis (in place); returns the posteriors ``{axis: (n, n_z)}``.

        ``m`` holds SI ``(n, 3)`` arrays (``displacement`` and ``slope`` are used); a new batch
        size starts every env from the prior."""
        n = np.shape(m["displacement"])[0]
        if n != self._num_envs:
            self.reset(num_envs=n)
        posteriors = {}
        for i, a in enumerate(self.axes):
            key = f"z_{a.axis}"
            z = self._state[key]
            y = np.stack([m["displacement"][:, i], m["slope"][:, i]], axis=1)
            gain = self._kalman_gain(i, a)  # (n, n_z, 2)
            z = z + np.einsum("enk,ek->en", gain, y - z @ a.Cz.T)
            self._state[key] = z
            posteriors[a.axis] = z
        self._posterior = posteriors
        return posteriors

    def filter_predict(self, action: np.ndarray) -> None:
        """The time update of every axis under the applied ``action`` ``(n, 3)`` in [-1, 1]."""
        for i, a in enumerate(self.axes):
            key = f"z_{a.axis}"
            self._state[key] = self._predicted(i, a, self._state[key], action[:, i])
        self._state["previous_action"] = action
        self._state["step"] = self._state["step"] + 1

    # the design of axis i, as the filter and the law use it (a gain-scheduled design overrides these)
    def _kalman_gain(self, i: int, a: AxisDesign) -> np.ndarray:
        """``(n, n_z, 2)``: each env's Kalman gain of axis ``i`` this period (time-varying at first)."""
        return a.gains[np.minimum(self._state["step"], len(a.gains) - 1)]

    def _predicted(self, i: int, a: AxisDesign, z: np.ndarray, action: np.ndarray) -> np.ndarray:
        """``(n, n_z)``: the filter's prediction of axis ``i`` from ``z`` under ``action`` ``(n,)``."""
        return z @ a.Az.T + action[:, None] * a.Bz

    def _feedback(self, i: int, a: AxisDesign, xi: np.ndarray, first: np.ndarray) -> np.ndarray:
        """``(n,)``: the LQR's action ``-K xi`` of axis ``i`` (``K0`` on an episode's first period)."""
        return -np.where(first, xi @ a.K0, xi @ a.K)

    def check_dt(self, dt: float) -> None:
        """A ValueError unless ``dt`` is the control period the design is for."""
        if not math.isclose(dt, self.control_dt, rel_tol=1e-9):
            raise ValueError(f"{type(self).__name__} is designed for dt = control_dt = {self.control_dt} s, got {dt}")

    def _command(self, posteriors: dict[str, np.ndarray]) -> np.ndarray:
        """``(n, 3)``: the LQR's actions (not clipped) from the filter's ``posteriors``."""
        first = self._state["step"] == 0
        action = np.zeros((self._num_envs, 3))
        for i, a in enumerate(self.axes):
            z = posteriors[a.axis]
            xi = np.concatenate([z[:, : a.n_x], self._state["previous_action"][:, i, None], z[:, a.n_x :]], axis=1)
            action[:, i] = self._feedback(i, a, xi, first)
        return action

    def _law(self, m: dict[str, np.ndarray], dt: float) -> np.ndarray:
        self.check_dt(dt)
        action = np.clip(self._command(self.filter_update(m)), -1.0, 1.0)
        self.filter_predict(action)
        return action * self.limits.vector()

    def __repr__(self) -> str:
        return f"LQGController({asdict(self.design)})"
