"""Agent-side Gymnasium wrappers: the task and its score are unchanged under each.

:class:`ActionRepeat`, for agents that decide less often than the task's 0.1 s control period,
is the single-env form of the SB3 adapter's ``action_repeat`` (:mod:`riser_gym.envs.sb3`), for
RL code that builds its own envs from ``gym.make`` (rl-zoo3's
``env_wrapper``, CleanRL, torchrl): one ``step`` holds the action for ``repeat`` control
periods, returns the observation after the last of them and the sum of their rewards, and stops
early where the episode ends. The cost parts of ``info`` are summed over the periods, the other
entries are the last period's. An episode's total reward (the benchmark's score) is the same sum
of 0.1 s rewards as without the wrapper, so a policy trained with it is scored on the plain task.
With ``ramp=True`` the action is ramped in from the previous step's over the ``repeat`` periods
(period ``i`` applies ``start + (action - start) i / repeat``; ``start`` zero at a reset): the
adapter's ``action_ramp``.

:class:`PreviousAction` appends the agent's previous action to the observation: the rate cost
``w_du |a_k - a_{k-1}|^2`` depends on it, and the sensors do not show it. The form of
``train.py --previous-action`` (``agents.factory.PreviousActionVecEnv``) for any library.

:class:`ActionScale` bounds the agent to a fraction of the force limits: the agent acts in
``[-1, 1]`` and the task receives ``scale`` times that. The score is the task's, in the task's
units (a policy trained with it is a policy of the plain task whose force never exceeds
``scale`` of the limits). The good policies here stay within 0.2-0.3 of the transverse limits,
while an off-policy agent's early, critic-driven actions go to the bounds and crash the riser
(results/README.md, "The force bound"). The form of ``train.py --action-scale``
(``agents.factory.ActionScaleVecEnv``) for any library; with :class:`ActionRepeat` and
:class:`PreviousAction`, it goes between them (the agent observes its own, unscaled action).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from riser_gym.checks import check_boolean, check_integer, check_number
from riser_gym.envs.task import COST_KEYS

__all__ = ["ActionRepeat", "ActionScale", "PreviousAction", "previous_action_space"]


class ActionRepeat(gym.Wrapper):
    """Hold (or, with ``ramp``, ramp in) each action for ``repeat`` (>= 1) control periods of the
    wrapped env."""

    def __init__(self, env: gym.Env, repeat: int = 10, ramp: bool = False) -> None:
        super().__init__(env)
        check_integer("repeat", repeat, 1)
        if check_boolean("ramp", ramp) and repeat == 1:
            raise ValueError("ramp needs repeat > 1 (a ramp over one period is a held action)")
        self.repeat, self.ramp = int(repeat), bool(ramp)
        self._start = np.zeros(env.action_space.shape)

    def reset(self, **kwargs):
        self._start = np.zeros(self.action_space.shape)
        return self.env.reset(**kwargs)

    def step(self, action):
        total, costs = 0.0, dict.fromkeys(COST_KEYS, 0.0)
        target = np.clip(np.asarray(action, dtype=float), self.action_space.low, self.action_space.high)
        for period in range(1, self.repeat + 1):
            if self.ramp:
                action = self._start + (target - self._start) * (period / self.repeat)  # float64, as the adapter
            obs, reward, terminated, truncated, info = self.env.step(action)
            total += float(reward)
            for key in COST_KEYS:
                costs[key] += float(info[key])
            if terminated or truncated:
                break
        self._start = target
        return obs, total, terminated, truncated, {**info, **costs}


class ActionScale(gym.ActionWrapper):
    """The agent's action, clipped to the action space, times ``scale`` in (0, 1]: the agent's
    unit action is ``scale`` of the force limits."""

    def __init__(self, env: gym.Env, scale: float = 1.0) -> None:
        super().__init__(env)
        self.scale = check_action_scale(scale)

    def action(self, action):
        space = self.env.action_space  # float64, as the SB3 form
        return np.clip(np.asarray(action, dtype=float), space.low, space.high) * self.scale


def check_action_scale(scale) -> float:
    """``scale`` as a float, if it is in (0, 1] (a fraction of the force limits)."""
    return check_number("action_scale", scale, 0.0, 1.0, low_open=True)


def previous_action_space(observation_space: gym.spaces.Box, action_space: gym.spaces.Box) -> gym.spaces.Box:
    """The observation space of ``[obs, previous action]`` (this wrapper's and the SB3 stack's)."""
    return gym.spaces.Box(
        np.concatenate([observation_space.low, action_space.low]).astype(np.float32),
        np.concatenate([observation_space.high, action_space.high]).astype(np.float32),
        dtype=np.float32,
    )


class PreviousAction(gym.Wrapper):
    """Observe ``[obs, previous action]``, the action clipped to the action space and zero at
    each reset."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.observation_space = previous_action_space(env.observation_space, env.action_space)
        self._zero = np.zeros(env.action_space.shape, dtype=np.float32)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return np.concatenate([obs, self._zero]).astype(np.float32), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        held = np.clip(np.asarray(action, dtype=np.float32), self.action_space.low, self.action_space.high)
        return np.concatenate([obs, held]).astype(np.float32), reward, terminated, truncated, info
