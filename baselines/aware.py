"""LQG designs that know the task suite's scenario: the actuator's dynamics, the sensors' faults,
the VIV current's drag, the heave-driven tension.

Each is :class:`baselines.lqg.LQGController` (the same linearised plant, the same cost, the
same disturbance model and noise levels) with what the env's config declares added to the
model; with the scenario off each *is* LQG (tests/baselines/test_aware.py).

**LQGActuatorController** (``lqg_actuator``). The env's :class:`riser_gym.envs.actuator.
ActuatorModel` per axis, in action units: delay line ``c_k = a_{k-d}``, saturation ``S``, rate
limit ``m = R dt`` per period, lag ``y_k = (1 - g) y_{k-1} + g x_k``, ``g = 1 - exp(-dt/tau)``.
Saturation and rate limit commute with the delay (a causal, memoryless-in-time-shift operator on
a sequence that starts at rest), so the controller applies them to its own command before it
sends it: the env's saturation and rate limiter then never act, and what remains between the
sent command and the force is linear and exact. Its state ``w_k = [a_{k-1} .. a_{k-d},
y_{k-1}]``,

    w+ = S_w w + s_w a,        y_k = h' w + h0 a,

is known to the controller (its own past commands), so the Kalman filter is LQG's, driven by the
modelled applied force ``y_k`` instead of the command (the augmented filter with the actuator
states' covariance zero). The LQR is designed on ``xi = [x, a_prev, d, w]`` with the env's cost
(effort and rate on the command, :func:`baselines.lqg.lqr_on_env_cost`). It ignores the
saturation and the rate limit in the design (they only clip); the knob against them is LQG's
``effort_scale`` (:data:`ACTUATOR_PRESETS`, tuned on training seeds).

**LQGFaultsController** (``lqg_faults``). The env's :class:`riser_gym.envs.sensor_faults.
SensorFaults`: the filter state gains the two sensors' biases per axis as random walks of the
declared drift (``sigma_b^2 dt`` per period, zero at a reset: the sensors start calibrated),
the measurement of a sensor whose validity flag is 0 is skipped (a held sample carries nothing
new), and an accepted measurement must pass a gate ``|nu| <= gate * sqrt(c P c' + r)`` on its
innovation (a spike of the declared outlier model is rejected; the gate is off when the model has
no outliers). With a per-period, per-env set of measurements the gains are time-varying, so each
env keeps its own error covariance: the Riccati recursion, sequential scalar updates (the noise
is diagonal). The prediction ``A P A' + Q`` is ``O(n_z^3)`` per env and axis; in the eigenbasis
of the filter's ``A`` (``A = V diag(lam) V^-1``, condition number ~1e3) it is the elementwise
``P_ij lam_i conj(lam_j) + Q_ij``, ``O(n_z^2)``, exact up to rounding (tested against the direct
recursion). Both updates run in numba kernels (:mod:`baselines._fault_kernels`) env by env, so
each env's covariance is read three times and written twice per period while it sits in cache
(``benchmarks/controllers.py`` times them).
Precomputed steady gains per validity pattern were not used: after an outage the optimal gain
is larger than the steady one, and with a single sensor the disturbance and bias states are not
detectable (no steady solution exists).

**What each design knows of the test.** ``lqg_actuator`` is designed on the env's own actuator:
on the test split, the deployed thrusters' delay and lag (the model-based premise: the plant is
known); ``lqg_actuator_train`` (:class:`LQGActuatorTrainController`) on the training split's, the
transfer a learned agent faces. ``lqg_faults`` uses only the biases' drift and whether outliers
occur, which the splits share (they differ in outage lengths and outlier rates, which the filter
does not use), so it is the same design on both. ``lqg_viv`` uses the training split's current.

**LQGVIVController** (``lqg_viv``). The env's :class:`riser_gym.wake.WakeCurrent`: LQG's static
load ``d_f`` is the wake current's mean drag, ``1/2 rho_w C_D D U_i^2`` on the scenario's profile
(uniform, sheared, or stepped at the middle of the split's step fractions) per unit ``U^2``, in
place of the base current's sheared profile (which the scenario replaces), with the prior
``E[U^4] / 2`` per axis over the split's speeds and uniform headings (the base design's
formula). It does not model the wake's lift or its fluid-added damping: on the hard level the
mean drag of the fast stepped current is what costs LQG, the lift next to nothing
(``python -m results.studies.suite_diagnostics.viv_drag``; docs/suite.md). :mod:`baselines.wake_lqg` (``lqg_wake``) adds
them: the coupled wake-structure model in the current's frame, on this design's in-line axis.

**LQGHeaveController** (``lqg_heave``). A gain schedule over the top tension: LQG's transverse
axes (``p``, ``q``; the tension does not act on the axial one) designed at each tension of a grid
``TENSION_GRID x T0`` (the linearised scheme at that pre-tension, the same cost, noise and
priors), and each period the LQR gain, the Kalman gain and the filter's model ``(A, b)``
interpolated linearly in the tension the env has now (held at the grid's ends). Frozen-time
scheduling: each period is designed as if the tension stayed. The tension is read each period from
the env's simulator, what a load cell on the tensioner measures; the agents' observation does not
carry it, so this design knows more than they can (``test_model``: it reads the deployed plant).
It also knows the episode's drawn pre-tension, which the random task varies by +-20 %. With the
tension at ``T0`` it *is* LQG.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np

from baselines.base import check_positive, env_config
from baselines.classical import task_preset
from baselines.lqg import (
    LQG_PRESETS,
    LQGController,
    LQGDesign,
    _designs,
    _disturbance_prior,
    _initial_shape_prior,
    check_stabilising,
    design_axes,
    lqr_on_env_cost,
)
from riser_gym.linear import HEADINGS, linearize, static_load_columns
from riser_gym.measurements import ForceLimits
from riser_gym.params import RiserParams

__all__ = [
    "ACTUATOR_PRESETS",
    "ActuatorAxisDesign",
    "LQGActuatorController",
    "LQGActuatorTrainController",
    "LQGFaultsController",
    "LQGHeaveController",
    "TENSION_GRID",
    "LQGVIVController",
    "actuator_axes_on",
    "fault_filters_on",
    "LinearActuator",
    "plant_reader",
    "top_tension_reader",
    "training_model",
    "wake_drag_columns",
]


# ====================================================================== actuator
@dataclass(frozen=True)
class LinearActuator:
    """An :class:`~riser_gym.envs.actuator.ActuatorModel` in action units (module docstring).

    Attributes:
        delay_periods: ``d``, the delay line's length.
        lag_gain: ``g = 1 - exp(-dt / tau)`` (1: no lag).
        saturation: ``S``, the largest command.
        max_step: ``R dt``, the largest change of the command per period (``None``: no limit).
    """

    delay_periods: int
    lag_gain: float
    saturation: float
    max_step: float | None

    @classmethod
    def of(cls, model, control_dt: float) -> LinearActuator:
        """The model of ``model`` (an ``ActuatorModel``) at the control period ``control_dt``."""
        lag_gain = 1.0 if model.lag == 0 else -math.expm1(-control_dt / model.lag)
        max_step = None if model.rate_limit is None else model.rate_limit * control_dt
        return cls(model.delay_periods(control_dt), lag_gain, model.saturation, max_step)

    @property
    def size(self) -> int:
        """The linear part's state: ``d`` past commands and the lag's output."""
        return self.delay_periods + 1

    def matrices(self):
        """``(S_w, s_w, h, h0)``: ``w+ = S_w w + s_w a``, the applied force ``y = h' w + h0 a``."""
        d, g = self.delay_periods, self.lag_gain
        h = np.zeros(d + 1)
        h[d] = 1.0 - g
        if d:
            h[d - 1] = g  # a_{k-d}, the oldest command of the line
            h0 = 0.0
        else:
            h0 = g
        S = np.zeros((d + 1, d + 1))
        s = np.zeros(d + 1)
        if d:
            S[1:d, : d - 1] = np.eye(d - 1)  # the line shifts by one
            s[0] = 1.0
        S[d] = h  # y_k, the next period's y_{k-1}
        s[d] = h0
        return S, s, h, h0

    def limit(self, command: np.ndarray, previous: np.ndarray) -> np.ndarray:
        """The command clipped to the saturation, then rate-limited from the previous one."""
        out = np.clip(command, -self.saturation, self.saturation)
        if self.max_step is not None:
            out = previous + np.clip(out - previous, -self.max_step, self.max_step)
        return out


@dataclass(frozen=True)
class ActuatorAxisDesign:
    """The LQR of one axis on ``xi = [x (n_x), a_prev, d (n_d), w (n_w)]``."""

    axis: str
    K: np.ndarray
    K0: np.ndarray
    P: np.ndarray
    F: np.ndarray
    G: np.ndarray
    n_x: int
    n_d: int

    @property
    def closed_loop_radius(self) -> float:
        """Spectral radius under ``a = -K xi`` of the plant, the previous command and the
        actuator states (the uncontrollable disturbance states left out)."""
        keep = np.r_[0 : self.n_x + 1, self.n_x + 1 + self.n_d : len(self.F)]
        closed = self.F - np.outer(self.G, self.K)
        return float(np.abs(np.linalg.eigvals(closed[np.ix_(keep, keep)])).max())


#: The effort knob per actuator level, keyed by the (saturation, rate limit) the level declares
#: (the same in its train and test splits), from training seeds only (docs/baselines.md); any
#: other actuator gets the random task's LQG preset.
ACTUATOR_PRESETS: dict[tuple[float, float | None], LQGDesign] = {}


@functools.lru_cache(maxsize=16)
def _actuator_designs(
    n_elements, control_dt, limits, weights, sensor_noise, design, randomization, actuator: LinearActuator
) -> tuple[ActuatorAxisDesign, ...]:
    base = _designs(n_elements, control_dt, limits, weights, sensor_noise, design, randomization)
    axes = actuator_axes_on(base, linearize(RiserParams(), n_elements, control_dt), weights, design, actuator)
    return check_stabilising(axes, "actuator-aware LQG design", f"{design} and {actuator}")


def actuator_axes_on(base, models, weights, design, actuator: LinearActuator, output=None) -> list[ActuatorAxisDesign]:
    """The LQR of each axis of ``base`` (LQG's :class:`~baselines.lqg.AxisDesign` s, or any with
    their layout) augmented with ``actuator`` (module docstring). ``output``: ``None``, the env's
    cost on the displacement from rest; else a function ``(axis design) -> C`` ``(n_y, n_x + 1 +
    n_d)``, the weighted output on LQG's ``xi`` (:func:`baselines.vibration.vibration_output`),
    extended by zeros over the actuator's states."""
    from baselines.vibration import lqr_on_output_cost

    S_w, s_w, h, h0 = actuator.matrices()
    n_w = len(s_w)
    out = []
    for i, a in enumerate(base):
        if i == 1 and design.effort_scale[1] == design.effort_scale[0] and output is None:
            out.append(replace(out[0], axis="q"))  # q is p (lqg._designs)
            continue
        n_x, n_d = a.n_x, a.n_d
        b = a.G[:n_x]  # the plant's input per unit (applied) force
        n = n_x + 1 + n_d + n_w
        wi = slice(n_x + 1 + n_d, n)
        F = np.zeros((n, n))
        F[: n_x + 1 + n_d, : n_x + 1 + n_d] = a.F
        F[n_x] = 0.0  # a_prev+ = a
        F[:n_x, wi] = np.outer(b, h)
        F[wi, wi] = S_w
        G = np.zeros(n)
        G[:n_x] = b * h0
        G[n_x] = 1.0
        G[wi] = s_w
        effort = weights[1] * design.effort_scale[i]
        if output is None:
            W = np.zeros(n_x)
            W[: models[i].n_nodes] = weights[0] * models[i].weights
            P, K, K0, *_ = lqr_on_env_cost(F, G, n_x, W, n_x, effort, weights[2])
        else:
            C = output(a)
            C = np.concatenate([C, np.zeros((len(C), n_w))], axis=1)
            P, K, K0, *_ = lqr_on_output_cost(F, G, C, weights[0] * models[i].weights, n_x, effort, weights[2])
        out.append(ActuatorAxisDesign(a.axis, K, K0, P, F, G, n_x, n_d))
    return out


class LQGActuatorController(LQGController):
    """LQG on the plant augmented with the env's actuator (module docstring).

    Args:
        actuator: the env's ``ActuatorModel`` (``None``: exactly :class:`LQGController`).
        Others: see :class:`baselines.lqg.LQGController`.

    ``from_env`` reads the actuator from the env's config and the design from
    :data:`ACTUATOR_PRESETS` (else the task's LQG preset).
    """

    def __init__(self, actuator=None, **kwargs) -> None:
        super().__init__(**kwargs)
        self.actuator = None if actuator is None else LinearActuator.of(actuator, self.control_dt)
        self.actuator_axes = None
        if self.actuator is not None:
            self.actuator_axes = _actuator_designs(*self.design_key, self.actuator)

    @classmethod
    def from_env(cls, env, **kwargs):
        config = env_config(env)
        actuator = kwargs.setdefault("actuator", config.actuator)
        if actuator is not None:
            key = (actuator.saturation, actuator.rate_limit)
            kwargs.setdefault("design", ACTUATOR_PRESETS.get(key, LQG_PRESETS[task_preset(config)]))
        return super().from_env(env, **kwargs)

    def _initial_state(self, n: int) -> dict[str, np.ndarray]:
        state = super()._initial_state(n)
        if self.actuator is not None:
            state["actuator"] = np.zeros((n, 3, self.actuator.size))  # idle thrusters
        return state

    def _law(self, m: dict[str, np.ndarray], dt: float) -> np.ndarray:
        if self.actuator is None:
            return super()._law(m, dt)
        self.check_dt(dt)
        posteriors = self.filter_update(m)
        first = self._state["step"] == 0
        previous = self._state["previous_action"]
        w = self._state["actuator"]
        command = np.zeros((self._num_envs, 3))
        for i, (a, c) in enumerate(zip(self.axes, self.actuator_axes, strict=True)):
            z = posteriors[a.axis]
            xi = np.concatenate([z[:, : a.n_x], previous[:, i, None], z[:, a.n_x :], w[:, i]], axis=1)
            command[:, i] = -np.where(first, xi @ c.K0, xi @ c.K)
        command = self.actuator.limit(np.clip(command, -1.0, 1.0), previous)
        S_w, s_w, h, h0 = self.actuator.matrices()
        applied = w @ h + h0 * command  # (n, 3): the force of this period, in action units
        self._state["actuator"] = w @ S_w.T + command[..., None] * s_w
        self.filter_predict(applied)
        self._state["previous_action"] = command
        return command * self.limits.vector()

    def __repr__(self) -> str:
        return f"LQGActuatorController({self.actuator}, {self.design})"


# ====================================================================== sensor faults
@dataclass(frozen=True)
class FaultFilter:
    """One axis's filter with sensor biases, in the eigenbasis of its transition matrix.

    ``z = [x, d, b_displacement, b_slope]`` (``b`` absent without a fault model).
    """

    Az: np.ndarray  # (n_z, n_z) real
    Bz: np.ndarray
    Cz: np.ndarray  # (2, n_z)
    noise_var: np.ndarray  # (2,)
    eigenvalues: np.ndarray  # (n_z,) complex
    V: np.ndarray  # (n_z, n_z) complex eigenvectors: z = V zeta
    V_real: np.ndarray  # its real and imaginary parts (the update kernel's real arithmetic)
    V_imag: np.ndarray
    H: np.ndarray  # (2, n_z) = Cz V
    decay: np.ndarray  # (n_z, n_z) lam_i conj(lam_j)
    process: np.ndarray  # (n_z, n_z) V^-1 Q V^-H
    prior_mean: np.ndarray
    prior: np.ndarray  # (n_z, n_z) V^-1 P0 V^-H
    n_lqg: int  # the length of LQG's filter state [x, d]


@functools.lru_cache(maxsize=16)
def _fault_filters(n_elements, control_dt, limits, weights, sensor_noise, design, randomization, drifts):
    base = _designs(n_elements, control_dt, limits, weights, sensor_noise, design, randomization)
    params = RiserParams()
    s = np.linspace(0.0, params.l, n_elements + 1)
    priors_x = _initial_shape_prior(params, randomization, s)
    priors_d = _disturbance_prior(randomization, ForceLimits(*limits))
    return fault_filters_on(base, priors_x, priors_d, control_dt, drifts)


def fault_filters_on(base, priors_x, priors_d, control_dt, drifts) -> tuple[FaultFilter, ...]:
    """The :class:`FaultFilter` of each axis of ``base`` (LQG's :class:`~baselines.lqg.AxisDesign` s,
    or any with their filter), with the priors ``priors_x``, ``priors_d`` of its state and
    disturbances and the sensors' bias ``drifts`` (``None``: no biases; module docstring)."""
    n_b = 0 if drifts is None else 2
    out = []
    for i, a in enumerate(base):
        n = len(a.Az)
        prior = np.zeros((n, n))
        prior[: a.n_x, : a.n_x] = priors_x[i][1]
        prior[a.n_x :, a.n_x :] = priors_d[i][1][: a.n_d, : a.n_d]
        Az = np.eye(n + n_b)
        Az[:n, :n] = a.Az
        Bz = np.concatenate([a.Bz, np.zeros(n_b)])
        Cz = np.concatenate([a.Cz, np.eye(2)[:, :n_b]], axis=1)
        Q = np.zeros((n + n_b, n + n_b))
        Q[:n, :n] = a.process_cov
        P0 = np.zeros_like(Q)
        P0[:n, :n] = prior
        if n_b:
            Q[n:, n:] = np.diag(np.square(drifts) * control_dt)  # zero prior: calibrated at a reset
        lam, V = np.linalg.eig(Az)
        Vi = np.linalg.inv(V)

        def modal(M, Vi=Vi):
            out = Vi @ M @ Vi.conj().T
            return 0.5 * (out + out.conj().T)

        out.append(
            FaultFilter(
                Az=Az,
                Bz=Bz,
                Cz=Cz,
                noise_var=np.diag(a.noise_cov).copy(),
                eigenvalues=lam,
                V=V,
                V_real=np.ascontiguousarray(V.real),
                V_imag=np.ascontiguousarray(V.imag),
                H=Cz @ V,
                decay=np.outer(lam, lam.conj()),
                process=modal(Q),
                prior_mean=np.concatenate([a.prior_mean, np.zeros(n_b)]),
                prior=modal(P0),
                n_lqg=n,
            )
        )
    return tuple(out)


class LQGFaultsController(LQGController):
    """LQG whose Kalman filter knows the env's sensor-fault model (module docstring).

    Args:
        sensor_faults: the env's ``SensorFaults`` (``None``: no biases, no gate, every sample
            taken; the filter is then LQG's, computed by the per-env recursion).
        gate: the innovation gate in standard deviations of the predicted innovation (used only
            when the fault model has outliers).
        Others: see :class:`baselines.lqg.LQGController`.
    """

    def __init__(self, sensor_faults=None, gate: float = 4.0, **kwargs) -> None:
        super().__init__(**kwargs)
        self.sensor_faults = sensor_faults
        self.gate = check_positive("LQGFaultsController", "gate", gate)
        drifts = None
        if sensor_faults is not None:
            drifts = (sensor_faults.displacement_bias_drift, sensor_faults.slope_bias_drift)
        self.gated = sensor_faults is not None and sensor_faults.outlier_probability > 0
        self.filters = _fault_filters(*self.design_key, drifts)

    @classmethod
    def from_env(cls, env, **kwargs):
        kwargs.setdefault("sensor_faults", env_config(env).sensor_faults)
        return super().from_env(env, **kwargs)

    def _initial_state(self, n: int) -> dict[str, np.ndarray]:
        state = super()._initial_state(n)
        for a, f in zip(self.axes, self.filters, strict=True):
            state[f"z_{a.axis}"] = np.tile(f.prior_mean, (n, 1))
            state[f"cov_{a.axis}"] = np.tile(f.prior, (n, 1, 1))  # modal error covariance
        state["rejected"] = np.zeros((n, 6), dtype=np.int64)  # gated samples, per sensor
        return state

    def reset(self, num_envs: int | None = None, env_mask=None) -> None:
        if env_mask is not None and not np.any(env_mask):
            return  # the per-env covariances are large: build a fresh state only when needed
        super().reset(num_envs=num_envs, env_mask=env_mask)

    @property
    def bias_estimate(self) -> np.ndarray:
        """``(n, 6)``: the estimated bias of each sensor (displacement p, q, r, then slope)."""
        out = np.zeros((self._num_envs, 6))
        for i, (a, f) in enumerate(zip(self.axes, self.filters, strict=True)):
            z = self._state[f"z_{a.axis}"]
            if len(f.prior_mean) > f.n_lqg:
                out[:, i], out[:, 3 + i] = z[:, f.n_lqg], z[:, f.n_lqg + 1]
        return out

    def filter_update(self, m: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Sequential scalar measurement updates of the valid, gated samples; returns LQG's
        posteriors ``{axis: (n, n_x + n_d)}`` (the bias states left out)."""
        n = np.shape(m["displacement"])[0]
        if n != self._num_envs:
            self.reset(num_envs=n)
        valid = m.get("valid")
        valid = np.ones((n, 6), dtype=bool) if valid is None else np.ascontiguousarray(valid, dtype=bool)
        displacement, slope = (np.ascontiguousarray(m[k], dtype=float) for k in ("displacement", "slope"))
        from baselines._fault_kernels import fault_update  # numba on demand: importing baselines stays light

        posteriors = {}
        for i, (a, f) in enumerate(zip(self.axes, self.filters, strict=True)):
            z, cov = self._state[f"z_{a.axis}"], self._state[f"cov_{a.axis}"]
            fault_update(
                cov,
                z,
                f.H,
                f.Cz,
                f.V_real,
                f.V_imag,
                f.noise_var,
                displacement,
                slope,
                valid,
                self._state["rejected"],
                i,
                float(self.gate),
                bool(self.gated),
            )
            posteriors[a.axis] = z[:, : f.n_lqg]
        self._posterior = posteriors
        return posteriors

    def filter_predict(self, action: np.ndarray) -> None:
        from baselines._fault_kernels import fault_predict

        for i, (a, f) in enumerate(zip(self.axes, self.filters, strict=True)):
            key = f"z_{a.axis}"
            self._state[key] = self._state[key] @ f.Az.T + action[:, i, None] * f.Bz
            fault_predict(self._state[f"cov_{a.axis}"], f.decay, f.process)
        self._state["previous_action"] = action
        self._state["step"] = self._state["step"] + 1

    def __repr__(self) -> str:
        return f"LQGFaultsController({self.sensor_faults}, gate={self.gate}, {self.design})"


# ====================================================================== VIV (the wake current's drag)
def wake_drag_columns(
    n_elements: int, control_dt: float, profile: str, step_fraction: float, params: RiserParams | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The ``p`` and ``q`` axes' responses ``(2N,)`` over one period, from rest, to the mean drag
    of a wake current of 1 m/s on ``profile`` (:class:`riser_gym.wake.WakeOscillator`) pushing
    along the axis: ``linearize``'s load column ``g`` for that current (central in the heading,
    lift and coupling off so that the wake stays at rest; the numpy reference)."""
    from riser_gym.simulator import RiserSimulator
    from riser_gym.wake import WakeOscillator

    params = RiserParams() if params is None else params
    n = n_elements
    sim = RiserSimulator(
        params, n_elements=n, num_envs=4, vessel_disturbance="none", distributed_load="none", backend="numpy"
    )
    steady = {"profile": profile, "speed": 1.0, "step_fraction": step_fraction, "lift_coefficient": 0.0}
    sim.set_wake([WakeOscillator(**steady, coupling=0.0, heading=h) for h in HEADINGS])
    sim.reset(displacement=np.zeros((3, n + 1)), wake=np.zeros(n + 1))
    return static_load_columns(sim, control_dt)


@functools.lru_cache(maxsize=16)
def _viv_designs(n_elements, control_dt, limits, weights, sensor_noise, design, randomization, current):
    """LQG's axes with the wake current's drag as the static load (module docstring); ``current``
    is ``(profile, (speed low, high), (step fraction low, high))``."""
    profile, speeds, steps = current
    params = RiserParams()
    models = list(linearize(params, n_elements, control_dt))
    columns = wake_drag_columns(n_elements, control_dt, profile, 0.5 * (steps[0] + steps[1]), params)
    for i, g in enumerate(columns):
        models[i] = replace(models[i], g=g)
    s = np.linspace(0.0, params.l, n_elements + 1)
    priors_x = _initial_shape_prior(params, randomization, s)
    priors_d = _disturbance_prior(replace(randomization, current_speed=speeds), ForceLimits(*limits))
    axes = design_axes(models, limits, weights, design, sensor_noise, priors_x, priors_d, reuse_p=False)
    return check_stabilising(axes, "VIV-aware LQG design", f"{design} and the current {current}")


class LQGVIVController(LQGController):
    """LQG whose static load is the VIV scenario's mean drag (module docstring).

    Args:
        viv: the env's ``WakeCurrent`` (``None``: exactly :class:`LQGController`).
        Others: see :class:`baselines.lqg.LQGController`.
    """

    def __init__(self, viv=None, **kwargs) -> None:
        super().__init__(**kwargs)
        self.viv = viv
        if viv is not None:
            current = (viv.profile, tuple(map(float, viv.speed)), tuple(map(float, viv.step_fraction)))
            self.axes = _viv_designs(*self.design_key, current)

    @classmethod
    def from_env(cls, env, **kwargs):
        """As LQG's, with the current of the scenario's *training* split (the speeds and step
        fractions a design could know before the test; :func:`training_model`)."""
        kwargs.setdefault("viv", training_model(env, "viv"))
        return super().from_env(env, **kwargs)

    def __repr__(self) -> str:
        return f"LQGVIVController({self.viv}, {self.design})"


# ====================================================================== heave (the tension's schedule)
#: The grid of the heave schedule, in multiples of the nominal pre-tension ``T0``: the random
#: task's pre-tension (0.8-1.2 ``T0``) times the heave's swing (0.5-1.5 on the hard level's test
#: split) spans 0.4-1.8. ``1.0`` is on it, where the schedule is LQG.
TENSION_GRID = (0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0)


@dataclass(frozen=True)
class TensionSchedule:
    """One transverse axis's designs over :data:`TENSION_GRID`, stacked: ``K`` ``(G, n_xi)``,
    ``K0`` ``(G, n_xi)``, ``Az`` ``(G, n_z, n_z)``, ``Bz`` ``(G, n_z)``, ``gains`` ``(G, T, n_z, 2)``
    (each design's time-varying Kalman gains, the shorter ones held at their steady gain)."""

    tensions: np.ndarray  # (G,) [N]
    K: np.ndarray
    K0: np.ndarray
    Az: np.ndarray
    Bz: np.ndarray
    gains: np.ndarray

    def weights(self, tension: np.ndarray) -> np.ndarray:
        """``(n, G)``: the linear interpolation weights of each env's tension (two non-zero,
        summing to 1; the nearest end of the grid outside it)."""
        t = np.clip(np.asarray(tension, dtype=float), self.tensions[0], self.tensions[-1])
        upper = np.clip(np.searchsorted(self.tensions, t, side="right"), 1, len(self.tensions) - 1)
        lower = upper - 1
        frac = (t - self.tensions[lower]) / (self.tensions[upper] - self.tensions[lower])
        out = np.zeros((len(t), len(self.tensions)))
        rows = np.arange(len(t))
        out[rows, lower] = 1.0 - frac
        out[rows, upper] = frac
        return out


@functools.lru_cache(maxsize=2)  # about 35 MB each, most of it the transient Kalman gains
def _heave_schedules(n_elements, control_dt, limits, weights, sensor_noise, design, randomization, grid):
    """The transverse axes' :class:`TensionSchedule` (p, then q; alike at rest, as in LQG)."""
    params = RiserParams()
    s = np.linspace(0.0, params.l, n_elements + 1)
    priors_x = _initial_shape_prior(params, randomization, s)
    priors_d = _disturbance_prior(randomization, ForceLimits(*limits))
    per_tension = [  # (p, q) at each tension of the grid; q is p where they are alike, as in LQG
        design_axes(
            linearize(params.replace(T=f * params.T), n_elements, control_dt),
            limits,
            weights,
            design,
            sensor_noise,
            priors_x,
            priors_d,
            axes=2,
        )
        for f in grid
    ]
    schedules = []
    for axis in range(2):
        axes = [pair[axis] for pair in per_tension]
        if axis == 1 and all(q.K is p.K for p, q in per_tension):
            schedules.append(schedules[0])
            continue
        check_stabilising(axes, "heave-scheduled LQG design", f"{design} at the tensions {grid} x T0")
        length = max(len(a.gains) for a in axes)
        gains = np.stack([np.concatenate([a.gains, np.repeat(a.gains[-1:], length - len(a.gains), 0)]) for a in axes])
        schedules.append(
            TensionSchedule(
                tensions=np.asarray(grid) * params.T,
                K=np.stack([a.K for a in axes]),
                K0=np.stack([a.K0 for a in axes]),
                Az=np.stack([a.Az for a in axes]),
                Bz=np.stack([a.Bz for a in axes]),
                gains=gains,
            )
        )
    return tuple(schedules)


def plant_reader(env, read):
    """A function of no arguments returning ``read(sim)`` now for the simulator ``sim`` of
    ``env``: a ``RiserVessel3D`` env (Gymnasium-wrapped or not), its native vector env, its SB3
    VecEnv (VecEnv wrappers such as VecNormalize included) or an SB3 DummyVecEnv of single envs
    (their readings concatenated). ``read`` returns one value per env of the simulator. A
    ``ValueError`` for anything else. What a design that reads the deployed plant reads."""
    holder = env
    while True:
        task = getattr(holder, "task", None)
        if task is not None and hasattr(task, "sim"):
            sim = task.sim
            return lambda: read(sim)
        if hasattr(holder, "venv"):  # an SB3 VecEnv wrapper
            holder = holder.venv
        elif hasattr(holder, "envs"):  # an SB3 DummyVecEnv of single envs
            readers = [plant_reader(e, read) for e in holder.envs]
            return lambda: np.concatenate([reader() for reader in readers])
        elif getattr(holder, "unwrapped", holder) is not holder:  # a Gymnasium wrapper
            holder = holder.unwrapped
        else:
            raise ValueError(f"cannot read the simulator of {env!r}: not a riser env (nor a vector env of them)")


def top_tension_reader(env):
    """A function of no arguments returning the top tension now [N], ``(num_envs,)``, of ``env``
    (the envs :func:`plant_reader` accepts)."""
    return plant_reader(env, lambda sim: sim.tension())


class LQGHeaveController(LQGController):
    """LQG gain-scheduled on the top tension (module docstring).

    Args:
        tension: a function of no arguments returning the top tension [N] now, ``(n,)`` (one per
            env of the batch :meth:`predict` is called with); ``None``: the nominal ``T0``, which
            makes the controller LQG. ``from_env`` reads it from the env's simulator.
        Others: see :class:`baselines.lqg.LQGController`.
    """

    def __init__(self, tension=None, **kwargs) -> None:
        if tension is not None and not callable(tension):
            raise ValueError(f"LQGHeaveController.tension must be a function returning the tension, got {tension!r}")
        super().__init__(**kwargs)
        self.tension = tension
        self.schedules = _heave_schedules(*self.design_key, TENSION_GRID)
        self._weights = None

    @classmethod
    def from_env(cls, env, **kwargs):
        kwargs.setdefault("tension", top_tension_reader(env))
        return super().from_env(env, **kwargs)

    def filter_update(self, m: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """LQG's update, with the interpolation weights of the tension now (used until the next)."""
        n = np.shape(m["displacement"])[0]
        tension = np.full(n, RiserParams().T) if self.tension is None else np.asarray(self.tension(), dtype=float)
        if tension.shape != (n,):
            raise ValueError(f"LQGHeaveController.tension() must return shape ({n},), got {tension.shape}")
        self._weights = self.schedules[0].weights(tension)  # (n, G)
        return super().filter_update(m)

    # the transverse axes' designs interpolated at the tension now; the axial axis is LQG's
    def _in_use(self):
        """``(g, rows, weights)`` for each grid design some env weighs now (two per env at most):
        the interpolations below touch only those."""
        for g in np.flatnonzero(self._weights.any(axis=0)):
            rows = np.flatnonzero(self._weights[:, g])
            yield g, rows, self._weights[rows, g, None]

    def _kalman_gain(self, i, a):
        if i == 2:
            return super()._kalman_gain(i, a)
        gains = self.schedules[i].gains  # (G, T, n_z, 2)
        step = np.minimum(self._state["step"], gains.shape[1] - 1)
        out = np.zeros((len(step), *gains.shape[2:]))
        for g, rows, w in self._in_use():
            out[rows] += w[:, :, None] * gains[g, step[rows]]
        return out

    def _predicted(self, i, a, z, action):
        if i == 2:
            return super()._predicted(i, a, z, action)
        schedule = self.schedules[i]
        out = action[:, None] * (self._weights @ schedule.Bz)
        for g, rows, w in self._in_use():
            out[rows] += w * (z[rows] @ schedule.Az[g].T)
        return out

    def _feedback(self, i, a, xi, first):
        if i == 2:
            return super()._feedback(i, a, xi, first)
        K, K0 = self._weights @ self.schedules[i].K, self._weights @ self.schedules[i].K0  # (n, n_xi)
        return -np.where(first, np.sum(xi * K0, axis=1), np.sum(xi * K, axis=1))

    def __repr__(self) -> str:
        return f"LQGHeaveController(grid={TENSION_GRID} x T0, {self.design})"


# ====================================================================== what a design may know
def training_model(env, field: str):
    """The scenario model ``field`` (``"actuator"``, ``"sensor_faults"``, ``"viv"``) of the env's
    task on its scenario's *training* split, whatever split the env runs: what a design could
    have known before the test, as a learned agent. The env's own model where it has no scenario."""
    config = env_config(env)
    if config.scenario is None:
        return getattr(config, field)
    from riser_gym.envs.task import TaskConfig

    return getattr(TaskConfig(scenario=config.scenario, level=config.level, suite_version=config.suite_version), field)


class LQGActuatorTrainController(LQGActuatorController):
    """:class:`LQGActuatorController` designed on the training split's actuator (its lag and
    delay; :func:`training_model`), scored on whatever split the env runs: the actuator-aware
    design under the same transfer as a learned agent (the plain ``lqg_actuator`` is designed on
    the env's own actuator, the deployed plant's)."""

    @classmethod
    def from_env(cls, env, **kwargs):
        kwargs.setdefault("actuator", training_model(env, "actuator"))
        return super().from_env(env, **kwargs)

    def __repr__(self) -> str:
        return f"LQGActuatorTrainController({self.actuator}, {self.design})"
