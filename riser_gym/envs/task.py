"""The riser-vessel control task on a batch: action -> force, state -> observation, reward, end.

One code path for every front end: the single env (:mod:`riser_gym.envs.riser_env`) runs a
batch of one, the native vector env (:mod:`riser_gym.envs.vector`) and the SB3 adapter
(:mod:`riser_gym.envs.sb3`) run a batch of ``num_envs``; all of them step one
:class:`~riser_gym.simulator.RiserSimulator` once per control period and differ only in
their autoreset rule. Randomness comes from one ``np.random.Generator`` per env, passed in
by the front end (its seeded ``np_random``), so a batched env and single envs seeded alike
draw the same numbers.

Per control period ``control_dt`` the force ``F = a * limits`` (action ``a`` clipped to
``[-1, 1]^3``) is held on the vessel, and the cost is

    cost = w_x * (1/l) int_0^l (p^2 + q^2 + r^2) ds  +  w_u * |a|^2  +  w_du * |a - a_prev|^2

at the end of the period (trapezoidal rule over the nodes; the first step of an episode has
no previous command and no rate term); ``reward = -cost``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from riser_gym.disturbances import resolve_distributed_load, resolve_vessel_disturbance
from riser_gym.envs.randomization import DomainRandomization
from riser_gym.measurements import ForceLimits, ObservationScales
from riser_gym.params import RiserParams
from riser_gym.simulator import RiserSimulator

__all__ = ["INFO_KEYS", "TaskConfig", "RiserTask"]

#: Keys of every step's and reset's ``info`` (the same at reset, with zero costs and force).
INFO_KEYS = (
    "displacement_cost",
    "effort_cost",
    "rate_cost",
    "mean_square_displacement",
    "time",
    "force",
    "termination_reason",
)
#: ``termination_reason`` values.
NOT_TERMINATED, NON_FINITE, DISPLACEMENT_LIMIT = "", "non_finite_state", "displacement_limit"
#: Observations are clipped to ``[-OBSERVATION_BOUND, OBSERVATION_BOUND]``, the finite bounds
#: of the space; inside the displacement limit the scaled signals of a controlled riser stay
#: far below it (order one on the paper's case).
OBSERVATION_BOUND = 100.0


def _number(name: str, value, *, low: float = 0.0, strict: bool = True, integer: bool = False):
    ok_type = (int, np.integer) if integer else (int, float, np.integer, np.floating)
    if isinstance(value, bool) or not isinstance(value, ok_type) or not math.isfinite(value):
        kind = "an integer" if integer else "a finite number"
        raise ValueError(f"{name} must be {kind}, got {value!r}")
    if (value <= low) if strict else (value < low):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {low}, got {value!r}")
    return int(value) if integer else float(value)


@dataclass(frozen=True)
class TaskConfig:
    """Everything that defines the task; built from the env's JSON-safe keyword arguments.

    Args:
        control_dt: control period [s]; a whole multiple of the simulator's step.
        n_elements: finite elements along the riser.
        domain_randomization: draw the plant of every episode (:class:`DomainRandomization`).
        sensor_noise: standard deviation of the Gaussian noise on the sampled top displacement
            and slope, in observation units (a fraction of :class:`ObservationScales`:
            ``1e-3`` is 1 cm and 1e-5 rad). The rates, differences of the noisy samples,
            carry it amplified by ``sqrt(2) / control_dt``.
        vessel_disturbance: ``"paper"`` or ``"none"``; the centre of the random draw.
        distributed_load: ``"current"`` or ``"none"``; the centre of the random draw.
        displacement_weight: ``w_x`` [1/m^2] on the mean-square displacement.
        effort_weight: ``w_u`` on ``|action|^2``.
        rate_weight: ``w_du`` on ``|action - previous action|^2`` (none on an episode's first
            step, which has no previous command). The defaults make the paper's adaptive law
            beat zero control and charge the sgn law's chattering (README, "Environments").
        displacement_limit: an episode terminates when any node is further than this [m] from
            rest in any direction.
        force_limits: ``(u, v, w)`` [N], the force of a unit action per axis.
        max_episode_steps: truncate after this many steps (``None``: never; the single env
            leaves this to Gymnasium's ``TimeLimit``).
    """

    control_dt: float = 0.1
    n_elements: int = 100
    domain_randomization: bool = False
    sensor_noise: float = 0.0
    vessel_disturbance: str = "paper"
    distributed_load: str = "current"
    displacement_weight: float = 0.01
    effort_weight: float = 0.1
    rate_weight: float = 100.0
    displacement_limit: float = 50.0
    force_limits: tuple[float, float, float] = (ForceLimits.u, ForceLimits.v, ForceLimits.w)
    max_episode_steps: int | None = None
    randomization: DomainRandomization = field(default_factory=DomainRandomization)
    scales: ObservationScales = field(default_factory=ObservationScales)

    def __post_init__(self) -> None:
        object.__setattr__(self, "control_dt", _number("control_dt", self.control_dt))
        object.__setattr__(
            self, "n_elements", _number("n_elements", self.n_elements, low=4, strict=False, integer=True)
        )
        if not isinstance(self.domain_randomization, (bool, np.bool_)):
            raise ValueError(f"domain_randomization must be True or False, got {self.domain_randomization!r}")
        object.__setattr__(self, "domain_randomization", bool(self.domain_randomization))
        object.__setattr__(self, "sensor_noise", _number("sensor_noise", self.sensor_noise, strict=False))
        for name in ("displacement_weight", "effort_weight", "rate_weight"):
            object.__setattr__(self, name, _number(name, getattr(self, name), strict=False))
        object.__setattr__(self, "displacement_limit", _number("displacement_limit", self.displacement_limit))
        for name, value in (
            ("vessel_disturbance", self.vessel_disturbance),
            ("distributed_load", self.distributed_load),
        ):
            if not isinstance(value, str):
                raise ValueError(f"{name} must be given by name (a str), got {value!r}")
        resolve_vessel_disturbance(self.vessel_disturbance)
        resolve_distributed_load(self.distributed_load)
        limits = tuple(self.force_limits) if isinstance(self.force_limits, (list, tuple)) else ()
        if len(limits) != 3:
            raise ValueError(f"force_limits must be three numbers (u, v, w) [N], got {self.force_limits!r}")
        object.__setattr__(self, "force_limits", tuple(_number("force_limits", f) for f in limits))
        if self.max_episode_steps is not None:
            steps = _number("max_episode_steps", self.max_episode_steps, low=1, strict=False, integer=True)
            object.__setattr__(self, "max_episode_steps", steps)

    @property
    def limits(self) -> ForceLimits:
        return ForceLimits(*self.force_limits)


class RiserTask:
    """A batch of ``num_envs`` riser-vessel control tasks on one batched simulator.

    The front end owns the random generators and the autoreset rule; this class owns the
    physics, the sensors, the reward and the episode end.
    """

    def __init__(self, num_envs: int, config: TaskConfig) -> None:
        self.config = config
        self.num_envs = num_envs
        self.nominal_params = RiserParams()
        self.nominal_vessel = resolve_vessel_disturbance(config.vessel_disturbance)
        self.nominal_load = resolve_distributed_load(config.distributed_load)
        # Born with the stiffest plant of the ranges, so that the time step the simulator picks
        # is stable for every draw; each reset then installs its episode's plant.
        born = (
            config.randomization.stiffest(self.nominal_params)
            if config.domain_randomization
            else self.nominal_params
        )
        self.sim = RiserSimulator(
            born,
            n_elements=config.n_elements,
            num_envs=num_envs,
            vessel_disturbance=self.nominal_vessel,
            distributed_load=self.nominal_load,
        )
        try:
            self.sim.steps_for(config.control_dt)
        except ValueError:
            raise ValueError(
                f"control_dt={config.control_dt} s must be a whole multiple of the simulator step "
                f"{self.sim.dt} s (n_elements={config.n_elements})"
            ) from None
        self.sim.set_params(self.nominal_params)
        self.force_limits = config.limits.vector()
        scales = config.scales.vector()
        self._inverse_scales = 1.0 / scales
        self._noise_std = config.sensor_noise * scales[:6]
        self._inverse_2h = 1.0 / (2.0 * self.sim.h)
        # trapezoidal weights of (1/l) int ds over the nodes
        self._mean_weights = np.full(config.n_elements + 1, 1.0 / config.n_elements)
        self._mean_weights[[0, -1]] *= 0.5
        self._limit_cost = config.displacement_weight * config.displacement_limit**2
        self._sample = np.zeros((num_envs, 6))
        self._previous_action = np.zeros((num_envs, 3))
        self._has_previous_action = np.zeros(num_envs, dtype=bool)
        self.elapsed_steps = np.zeros(num_envs, dtype=np.int64)

    # ------------------------------------------------------------------ sensors
    def _measure(self, x: np.ndarray, envs, rngs: Sequence[np.random.Generator]) -> np.ndarray:
        """Sampled top displacement and slope ``(k, 6)`` of the fields ``x`` ``(k, 3, N + 1)``
        of envs ``envs``, with sensor noise (the slope by a second-order one-sided difference)."""
        top = x[:, :, -3:]
        sample = np.empty((len(top), 6))
        sample[:, :3] = top[:, :, 2]
        sample[:, 3:] = (3.0 * top[:, :, 2] - 4.0 * top[:, :, 1] + top[:, :, 0]) * self._inverse_2h
        if self.config.sensor_noise > 0.0:
            for row, e in enumerate(envs):
                sample[row] += self._noise_std * rngs[e].standard_normal(6)
        return sample

    def _observe(self, sample: np.ndarray, rates: np.ndarray, all_finite: bool) -> np.ndarray:
        obs = np.concatenate((sample, rates), axis=1)
        obs *= self._inverse_scales
        if not all_finite:  # a frozen non-finite env still needs an observation inside the space
            obs = np.nan_to_num(obs, nan=0.0, posinf=OBSERVATION_BOUND, neginf=-OBSERVATION_BOUND)
        obs.clip(-OBSERVATION_BOUND, OBSERVATION_BOUND, out=obs)
        return obs.astype(np.float32)

    def _node_mean(self, values: np.ndarray) -> np.ndarray:
        """``(1/l) int ds`` of ``(k, N + 1)`` nodal values, row by row (no BLAS, so that a row's
        result does not depend on the batch size: the vector env equals single envs exactly)."""
        return (values * self._mean_weights).sum(axis=1)

    # ------------------------------------------------------------------ episode
    def reset(self, ids, rngs: Sequence[np.random.Generator], options: dict | None = None):
        """Start new episodes in envs ``ids`` (indices); ``rngs[e]`` is env e's generator.

        Options (all optional): ``displacement`` and ``velocity``, ``(3, N + 1)`` initial
        fields [m], [m/s] that replace the task's initial state (after the random draw, so the
        draws stay aligned). With an initial velocity the first observation's rates are its
        exact top values; at rest they are zero (no sample precedes the first).

        Returns:
            ``(observation (k, 12) float32, info dict of (k, ...) arrays)``.
        """
        ids = np.asarray(ids, dtype=np.int64)
        options = dict(options or {})
        unknown = set(options) - {"displacement", "velocity"}
        if unknown:
            raise ValueError(f"reset options must be among 'displacement', 'velocity'; got {sorted(unknown)}")
        displacement = None
        if self.config.domain_randomization:
            draws = [
                self.config.randomization.draw(
                    rngs[e], self.nominal_params, self.nominal_vessel, self.nominal_load, self.sim.s
                )
                for e in ids
            ]
            self.sim.set_params([d.params for d in draws], ids)
            self.sim.set_disturbances(
                [d.vessel_disturbance for d in draws], [d.distributed_load for d in draws], ids
            )
            displacement = np.stack([d.displacement for d in draws])
        if options.get("displacement") is not None:
            displacement = options["displacement"]
        self.sim.reset(displacement=displacement, velocity=options.get("velocity"), env_ids=ids)
        x = self.sim.displacement[ids]
        sample = self._measure(x, ids, rngs)
        self._sample[ids] = sample
        self._previous_action[ids] = 0.0
        self._has_previous_action[ids] = False
        self.elapsed_steps[ids] = 0
        if options.get("velocity") is None:
            rates = np.zeros((len(ids), 6))
        else:
            rates = np.concatenate([self.sim.top_velocity[ids], self.sim.top_slope_rate[ids]], axis=1)
        k = len(ids)
        info = {
            "displacement_cost": np.zeros(k),
            "effort_cost": np.zeros(k),
            "rate_cost": np.zeros(k),
            "mean_square_displacement": self._node_mean((x * x).sum(axis=1)),
            "time": np.zeros(k),
            "force": np.zeros((k, 3)),
            "termination_reason": np.full(k, NOT_TERMINATED, dtype=object),
        }
        return self._observe(sample, rates, True), info

    def check_action(self, action) -> np.ndarray:
        """The ``(num_envs, 3)`` float action, refusing wrong shapes and non-finite values."""
        arr = np.asarray(action, dtype=float)
        if arr.shape != (self.num_envs, 3):
            if self.num_envs == 1 and arr.shape == (3,):
                arr = arr[None]
            else:
                expected = "(3,)" if self.num_envs == 1 else f"({self.num_envs}, 3)"
                raise ValueError(f"action must have shape {expected}, got {arr.shape}")
        if not np.isfinite(arr).all():
            raise ValueError(f"action must be finite, got {action!r}")
        return arr

    def step(self, action, rngs: Sequence[np.random.Generator], skip=None):
        """Advance every env one control period under ``action`` (``(num_envs, 3)``).

        ``skip`` (bool mask) marks envs the caller will reset right after: they are advanced
        with the batch (the simulator steps all envs), but draw no noise and leave their
        bookkeeping alone, so their generators stay aligned with a single env's. The
        returned arrays then cover only the other envs, in order.

        Returns:
            ``(observation, reward, terminated, truncated, info)`` arrays over the batch.
        """
        config = self.config
        action = np.clip(self.check_action(action), -1.0, 1.0)
        force = action * self.force_limits
        self.sim.advance(force, config.control_dt)
        x, finite, t = self.sim.displacement, self.sim.finite, self.sim.t
        if skip is None:
            ids, envs = slice(None), range(self.num_envs)
        else:
            ids = envs = np.flatnonzero(~skip)
            x, finite, t, action, force = x[ids], finite[ids], t[ids], action[ids], force[ids]
        all_finite = bool(finite.all())

        sample = self._measure(x, envs, rngs)
        rates = (sample - self._sample[ids]) * (1.0 / config.control_dt)
        self._sample[ids] = sample
        observation = self._observe(sample, rates, all_finite)

        squared = x * x
        mean_square = self._node_mean(squared.sum(axis=1))
        beyond = squared.max(axis=(1, 2)) > config.displacement_limit**2
        displacement_cost = config.displacement_weight * mean_square
        effort_cost = config.effort_weight * (action * action).sum(axis=1)
        change = action - self._previous_action[ids]
        if not self._has_previous_action.all():  # the first command of an episode has no rate
            change[~self._has_previous_action[ids]] = 0.0
            self._has_previous_action[ids] = True
        rate_cost = config.rate_weight * (change * change).sum(axis=1)
        self._previous_action[ids] = action

        terminated = beyond
        reason = np.full(len(mean_square), NOT_TERMINATED, dtype=object)
        if not all_finite:
            displacement_cost = np.where(finite, displacement_cost, self._limit_cost)
            mean_square = np.where(finite, mean_square, np.nan)
            terminated = beyond | ~finite
        if terminated.any():
            reason[beyond] = DISPLACEMENT_LIMIT
            reason[~finite] = NON_FINITE
        reward = -(displacement_cost + effort_cost + rate_cost)
        self.elapsed_steps[ids] += 1
        if config.max_episode_steps is None:
            truncated = np.zeros(len(reward), dtype=bool)
        else:
            truncated = self.elapsed_steps[ids] >= config.max_episode_steps
        info = {
            "displacement_cost": displacement_cost,
            "effort_cost": effort_cost,
            "rate_cost": rate_cost,
            "mean_square_displacement": mean_square,
            "time": t,
            "force": force,
            "termination_reason": reason,
        }
        return observation, reward, terminated, truncated, info
