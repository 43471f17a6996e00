"""Agent-side transforms: the task and its score are unchanged under each.

Each transform is written once, as a batched core (numpy only), with thin shells around it:
the Gymnasium wrapper here (for RL code that builds its envs from ``gym.make``: rl-zoo3's
``env_wrapper``, CleanRL, torchrl), the SB3 ``VecEnv`` wrapper and the policy form (a policy of
the plain 0.1 s task, SB3's ``predict``) in :mod:`riser_gym.envs.sb3_transforms`:

* :class:`ActionRepeatCore`, an agent that decides every ``repeat`` control periods: its action
  is held for them (or, with ``ramp``, ramped in from its previous decision's: period ``i``
  applies ``start + (action - start) i / repeat``, ``start`` zero at an episode's start, a
  first-order hold that spreads a change's rate cost over the periods). One agent step returns
  the observation after the last period and the sum of the periods' rewards, and stops where the
  episode ends; the cost parts of ``info`` are summed, the other entries the last period's. An
  episode's total reward (the score) is the same sum of 0.1 s rewards as without it.
* :func:`scale_action`, an agent bounded to a fraction ``scale`` of the force limits: it acts in
  ``[-1, 1]`` and the task receives ``scale`` times that (off-policy agents from scratch push
  their early actions to the bounds, where the riser crashes).
* :class:`PreviousActionCore`, the agent's previous action appended to its observation: the
  rate cost ``w_du |a_k - a_{k-1}|^2`` depends on it, and the sensors do not show it.

Stacked, :class:`ActionRepeat` goes innermost and :class:`PreviousAction` outermost, with
:class:`ActionScale` between them (the agent observes its own, unscaled action).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from riser_gym.checks import check_boolean, check_integer, check_number
from riser_gym.envs.task import COST_KEYS

__all__ = [
    "ActionRepeat",
    "ActionRepeatCore",
    "ActionScale",
    "PreviousAction",
    "PreviousActionCore",
    "check_action_scale",
    "previous_action_space",
    "scale_action",
]


class ActionRepeatCore:
    """The decision schedule of ``num_envs`` agents that decide every ``repeat`` periods.

    ``target`` is each env's latest decision, ``start`` the one before it (zero after
    :meth:`reset`): :meth:`action` is the action of a period of the decision's interval."""

    def __init__(self, repeat: int, ramp: bool, num_envs: int, size: int = 3) -> None:
        check_integer("repeat", repeat, 1)
        if check_boolean("ramp", ramp) and repeat == 1:
            raise ValueError("ramp needs repeat > 1 (a ramp over one period is a held action)")
        self.repeat, self.ramp = int(repeat), bool(ramp)
        self.start = np.zeros((num_envs, size))
        self.target = np.zeros((num_envs, size))

    def reset(self, rows=None) -> None:
        """Envs ``rows`` (all by default) start an episode: no decision before the next."""
        rows = slice(None) if rows is None else rows
        self.start[rows] = 0.0
        self.target[rows] = 0.0

    def decide(self, actions: np.ndarray, rows=None) -> None:
        """Envs ``rows`` (all by default) take the decision ``actions[rows]``."""
        rows = slice(None) if rows is None else rows
        self.start[rows] = self.target[rows]
        self.target[rows] = actions[rows]

    def action(self, period) -> np.ndarray:
        """The action of ``period`` (1 to ``repeat``, one per env or one for all) of the current
        decisions: the decision held, or ramped in from the one before."""
        if not self.ramp:
            return self.target
        fraction = np.asarray(period) / self.repeat
        if fraction.ndim:
            fraction = fraction[:, None]
        return self.start + (self.target - self.start) * fraction


def scale_action(action, scale: float) -> np.ndarray:
    """The agent's action clipped to ``[-1, 1]`` (float64), times ``scale``; NaN passes the clip,
    so the task still refuses it by name."""
    return np.clip(np.asarray(action, dtype=float), -1.0, 1.0) * scale


class PreviousActionCore:
    """The previous actions of ``num_envs`` agents (zero at an episode's start), appended to
    their observations."""

    def __init__(self, num_envs: int, size: int = 3) -> None:
        self.previous = np.zeros((num_envs, size), dtype=np.float32)

    def reset(self, rows=None) -> None:
        self.previous[slice(None) if rows is None else rows] = 0.0

    def observe(self, obs: np.ndarray, previous: np.ndarray | None = None) -> np.ndarray:
        """``[obs, previous action]`` (float32) of each env."""
        previous = self.previous if previous is None else previous
        return np.concatenate([obs, previous], axis=-1).astype(np.float32)

    @staticmethod
    def held(actions) -> np.ndarray:
        """The actions as the agent observes them: clipped to ``[-1, 1]``, float32."""
        return np.clip(np.asarray(actions, dtype=np.float32), -1.0, 1.0)

    def record(self, actions) -> np.ndarray:
        """The agents act ``actions``: their next observations show them; returns them held."""
        self.previous[:] = self.held(actions)
        return self.previous


class ActionRepeat(gym.Wrapper):
    """Hold (or, with ``ramp``, ramp in) each action for ``repeat`` (>= 1) control periods of the
    wrapped env (:class:`ActionRepeatCore`)."""

    def __init__(self, env: gym.Env, repeat: int = 10, ramp: bool = False) -> None:
        super().__init__(env)
        self.core = ActionRepeatCore(repeat, ramp, 1, env.action_space.shape[0])

    @property
    def repeat(self) -> int:
        return self.core.repeat

    @property
    def ramp(self) -> bool:
        return self.core.ramp

    def reset(self, **kwargs):
        self.core.reset()
        return self.env.reset(**kwargs)

    def step(self, action):
        total, costs = 0.0, dict.fromkeys(COST_KEYS, 0.0)
        if self.ramp:
            self.core.decide(np.clip(np.asarray(action, dtype=float), -1.0, 1.0)[None])
        for period in range(1, self.repeat + 1):
            period_action = self.core.action(period)[0] if self.ramp else action
            obs, reward, terminated, truncated, info = self.env.step(period_action)
            total += float(reward)
            for key in COST_KEYS:
                costs[key] += float(info[key])
            if terminated or truncated:
                break
        return obs, total, terminated, truncated, {**info, **costs}


class ActionScale(gym.ActionWrapper):
    """The agent's action, clipped to ``[-1, 1]``, times ``scale`` in (0, 1]: the agent's unit
    action is ``scale`` of the force limits (:func:`scale_action`)."""

    def __init__(self, env: gym.Env, scale: float = 1.0) -> None:
        super().__init__(env)
        self.scale = check_action_scale(scale)

    def action(self, action):
        return scale_action(action, self.scale)


def check_action_scale(scale) -> float:
    """``scale`` as a float, if it is in (0, 1] (a fraction of the force limits)."""
    return check_number("action_scale", scale, 0.0, 1.0, low_open=True)


def previous_action_space(observation_space: gym.spaces.Box, action_space: gym.spaces.Box) -> gym.spaces.Box:
    """The observation space of ``[obs, previous action]`` (every form of the transform)."""
    return gym.spaces.Box(
        np.concatenate([observation_space.low, action_space.low]).astype(np.float32),
        np.concatenate([observation_space.high, action_space.high]).astype(np.float32),
        dtype=np.float32,
    )


class PreviousAction(gym.Wrapper):
    """Observe ``[obs, previous action]``, the action clipped to ``[-1, 1]`` and zero at each
    reset (:class:`PreviousActionCore`)."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.observation_space = previous_action_space(env.observation_space, env.action_space)
        self.core = PreviousActionCore(1, env.action_space.shape[0])

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.core.reset()
        return self.core.observe(obs[None])[0], info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.core.record(np.asarray(action)[None])
        return self.core.observe(obs[None])[0], reward, terminated, truncated, info
