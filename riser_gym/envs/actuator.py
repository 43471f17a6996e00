"""Actuator realism: the thrusters between the agent's command and the force on the vessel.

Without a model (``TaskConfig.actuator=None``, the default) the force of a period is the
command itself, ``F = a * force_limits``, as the project always had. With an
:class:`ActuatorModel` the command goes through four stages once per control period ``dt``
(the simulator holds the resulting force over the period), per axis ``i`` with limit ``L_i``:

1. transport delay of ``d = delay / dt`` whole periods: ``c_k = F_{k-d}`` (0 before the
   episode's first command: the thrusters start idle);
2. thrust saturation: ``s_k = clip(c_k, -S L_i, S L_i)``, ``S = saturation``;
3. rate limit (the allocator's slew limit on the thrust set point):
   ``x_k = x_{k-1} + clip(s_k - x_{k-1}, -R L_i dt, R L_i dt)``, ``R = rate_limit`` [1/s]
   (the fraction of the limit the set point may move per second), ``x_{-1} = 0``;
4. first-order thruster lag ``tau y' = x - y``, discretised exactly for a set point held
   over the period: ``y_k = y_{k-1} + (1 - exp(-dt / tau)) (x_k - y_{k-1})``, ``y_{-1} = 0``.
   The applied force of period ``k`` is ``y_k``, the lag's value at the period's end (so
   ``tau = 0`` is exactly the instantaneous force; a held step of 1 gives ``1 - exp(-t/tau)``
   at ``t = (k + 1) dt``).

Why this order, and not lag before rate limit: the lag's output is a convex combination of
its inputs, so with the rate limiter before it every bound also holds on the *applied* force:
``|y_k| <= S L_i`` and ``|y_k - y_{k-1}| <= R L_i dt`` (the difference equation contracts the
set point's steps), and the lag needs one state (the force) instead of two. Physically the
allocation system saturates and slews the set point; the thruster (propeller spin-up, pitch)
follows it with its own time constant.

The cost's effort and rate terms stay on the agent's command ``a`` (what the agent chose), not
on the applied force; ``info["force"]`` is the applied force. The state (delay line, rate
limiter's set point, lag output) is per env and zero at every reset.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from riser_gym.checks import check_number

__all__ = ["LEVELS", "LEVELS_V2", "Actuator", "ActuatorModel", "limit_and_lag"]

#: Allowed ranges of :class:`ActuatorModel`'s fields.
MAX_TIME_CONSTANT = 1.0e3  # [s], of ``lag``
MAX_DELAY = 1.0e3  # [s]
MAX_DELAY_PERIODS = 100_000  # the delay line's length
MAX_RATE_LIMIT = 1.0e3  # [1/s]


@dataclass(frozen=True)
class ActuatorModel:
    """The thrusters' limits and dynamics, the same on the three axes (module docstring).

    Attributes:
        saturation: the largest thrust, a fraction of ``force_limits`` per axis, in (0, 1].
        rate_limit: the largest change of the thrust set point per second, a fraction of
            ``force_limits`` [1/s], in (0, 1e3]; ``None``: no rate limit.
        lag: the time constant ``tau`` [s] of the first-order thruster lag, in [0, 1e3]
            (0: none).
        delay: the transport delay [s] in [0, 1e3], a whole number of control periods
            (checked against ``control_dt`` by :class:`riser_gym.envs.task.TaskConfig`).
    """

    saturation: float = 1.0
    rate_limit: float | None = None
    lag: float = 0.0
    delay: float = 0.0

    def __post_init__(self) -> None:
        number = check_number
        object.__setattr__(self, "saturation", number("actuator.saturation", self.saturation, 0.0, 1.0, low_open=True))
        if self.rate_limit is not None:
            rate = number("actuator.rate_limit", self.rate_limit, 0.0, MAX_RATE_LIMIT, low_open=True)
            object.__setattr__(self, "rate_limit", rate)
        object.__setattr__(self, "lag", number("actuator.lag", self.lag, 0.0, MAX_TIME_CONSTANT))
        object.__setattr__(self, "delay", number("actuator.delay", self.delay, 0.0, MAX_DELAY))

    def delay_periods(self, control_dt: float) -> int:
        """The delay in control periods; a ``ValueError`` unless it is a whole number of them."""
        periods = round(self.delay / control_dt)
        if abs(periods * control_dt - self.delay) > 1e-9 * max(1.0, self.delay) or periods > MAX_DELAY_PERIODS:
            raise ValueError(
                f"actuator.delay must be a whole number of control periods (control_dt={control_dt:g} s) "
                f"of at most {MAX_DELAY_PERIODS}, got {self.delay:g} s"
            )
        return periods


class Actuator:
    """An :class:`ActuatorModel` on a batch of ``num_envs`` envs: its per-env state and step.

    Args:
        model: the thrusters.
        num_envs: batch size.
        force_limits: ``(3,)`` [N], the force of a unit action per axis.
        control_dt: the control period [s].
    """

    def __init__(self, model: ActuatorModel, num_envs: int, force_limits: np.ndarray, control_dt: float) -> None:
        self.model = model
        self.delay_periods = model.delay_periods(control_dt)
        self.saturation = model.saturation * np.asarray(force_limits, dtype=float)
        self.max_step = None if model.rate_limit is None else model.rate_limit * control_dt * force_limits
        # exact discretisation of tau y' = x - y over one period with x held
        self.lag_gain = 1.0 if model.lag == 0 else -math.expm1(-control_dt / model.lag)
        self.delay_line = np.zeros((self.delay_periods, num_envs, 3))
        self.slot = 0  # the delay line's oldest entry; every env steps every period, so one slot serves all
        self.set_point = np.zeros((num_envs, 3))
        self.force = np.zeros((num_envs, 3))

    def reset(self, ids) -> None:
        """Idle thrusters in envs ``ids``: empty delay line, zero set point and force."""
        self.delay_line[:, ids] = 0.0
        self.set_point[ids] = 0.0
        self.force[ids] = 0.0

    def apply(self, command: np.ndarray) -> np.ndarray:
        """The applied force ``(num_envs, 3)`` [N] of this period for the commanded one."""
        if self.delay_periods:
            delayed = self.delay_line[self.slot].copy()
            self.delay_line[self.slot] = command
            self.slot = (self.slot + 1) % self.delay_periods
        else:
            delayed = command
        self.set_point, force = limit_and_lag(
            delayed, self.set_point, self.force, self.saturation, self.max_step, self.lag_gain, np.clip
        )
        self.force = force.copy()
        return force.copy()


def limit_and_lag(delayed, set_point, force, saturation, max_step, lag_gain: float, clip):
    """Stages 2-4 of the module docstring for one period: ``(set point, applied force)`` from
    the delayed command and the previous set point and force. ``clip(a, low, high)`` is the
    array library's (``np.clip``, ``torch.clamp``), so the numpy env and the differentiable torch
    task (:class:`agents.apg.TorchActuator`) share this arithmetic."""
    target = clip(delayed, -saturation, saturation)
    if max_step is not None:
        target = set_point + clip(target - set_point, -max_step, max_step)
    if lag_gain == 1.0:
        return target, target
    return target, force + lag_gain * (target - force)


#: The actuator levels of the task suite: JSON-safe ``TaskConfig`` kwargs for a training split and
#: a disjoint test split, applied on top of the random task (``RiserVessel3DRandom-v1``'s kwargs).
#: A level is its dead time ``delay + lag`` (0.2 s, 1 s, 3 s); training sees a lag-heavy split of
#: it, the test a delay-heavy one (a delay is the harder of the two: it gives no early sign of the
#: response), so a policy is tested on actuator dynamics it never saw. Saturation and the rate
#: limit tighten with the level and are the same in both splits (docs/scenarios/actuator.md).
LEVELS = {
    "easy": {
        "train": {"actuator": {"saturation": 0.8, "rate_limit": 1.0, "lag": 0.2, "delay": 0.0}},
        "test": {"actuator": {"saturation": 0.8, "rate_limit": 1.0, "lag": 0.1, "delay": 0.1}},
    },
    "medium": {
        "train": {"actuator": {"saturation": 0.6, "rate_limit": 0.5, "lag": 0.7, "delay": 0.3}},
        "test": {"actuator": {"saturation": 0.6, "rate_limit": 0.5, "lag": 0.3, "delay": 0.7}},
    },
    "hard": {
        "train": {"actuator": {"saturation": 0.4, "rate_limit": 0.2, "lag": 2.0, "delay": 1.0}},
        "test": {"actuator": {"saturation": 0.4, "rate_limit": 0.2, "lag": 1.0, "delay": 2.0}},
    },
}


#: Version 2 of the levels (issue 34; :mod:`riser_gym.scenarios`): version 1's, unchanged; the
#: suite's criterion on the hard level (the mechanism off lowers the best design's cost by at least
#: 20 %) is measured by ``python -m results.studies.mechanism.criterion`` (docs/suite.md).
LEVELS_V2 = LEVELS
