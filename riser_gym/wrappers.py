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
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from riser_gym.checks import check_boolean, check_integer
from riser_gym.envs.task import COST_KEYS

__all__ = ["ActionRepeat", "PreviousAction", "previous_action_space"]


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
