"""Residual RL as an SB3 ``VecEnvWrapper``, on the arithmetic of :mod:`baselines.residual`
(whose ``ResidualWrapper`` is the same for a single Gymnasium env, tested bit for bit equal).

The agent's action ``a`` in ``[-1, 1]^3`` is a correction added to the base law's force:

    force = clip(base_law(obs) + alpha * u_max * c, -u_max, u_max)

with ``c = a``, or with smoothing ``beta`` the low-pass ``c_k = beta c_{k-1} + (1 - beta) a_k``
(``c = 0`` at each episode start). The base law's states advance inside the wrapper once per
step and reset where an episode starts, exactly as when the law runs alone; so with
``alpha = 0`` (or a policy that outputs zeros) the rollout is the base law's, bit for bit. The
agent observes ``[obs, base_action]`` (and ``c_{k-1}`` with smoothing).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from baselines.adaptive import AdaptiveRobustController
from baselines.base import BoundaryPolicy
from baselines.residual import ResidualCore

__all__ = ["ResidualVecEnv"]


class ResidualVecEnv(VecEnvWrapper):
    """Learn a correction on top of a model-based base law (the adaptive law by default).

    Args:
        venv: an SB3 VecEnv of a riser task (the native batch adapter or a DummyVecEnv).
        alpha: size of the correction as a fraction of the force limits, in [0, 1].
        base: the base law; ``None`` is :class:`AdaptiveRobustController` read from ``venv``.
        smoothing: the correction's low-pass factor, in [0, 1).
    """

    def __init__(
        self, venv: VecEnv, alpha: float = 0.2, base: BoundaryPolicy | None = None, smoothing: float = 0.0
    ) -> None:
        base = AdaptiveRobustController.from_env(venv) if base is None else base
        self.core = ResidualCore(base, alpha, smoothing, venv.num_envs)
        observation_space = self.core.observation_space(venv.observation_space)
        action_space = spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        super().__init__(venv, observation_space=observation_space, action_space=action_space)

    @property
    def alpha(self) -> float:
        return self.core.alpha

    @property
    def smoothing(self) -> float:
        return self.core.smoothing

    @property
    def base(self):
        return self.core.base

    def reset(self) -> np.ndarray:
        return self.core.reset(self.venv.reset())

    def step_async(self, actions: np.ndarray) -> None:
        self._base_action = self.core.base_action.copy()
        self.venv.step_async(self.core.env_action(actions))

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        done_ids = np.flatnonzero(dones)
        if len(done_ids):
            terminal = obs.copy()
            for i in done_ids:
                terminal[i] = infos[i]["terminal_observation"]
            for i, augmented in zip(done_ids, self.core.final_observation(terminal, done_ids), strict=True):
                infos[i]["terminal_observation"] = augmented
        for i in range(self.num_envs):
            infos[i]["base_action"] = self._base_action[i].copy()
            infos[i]["residual_action"] = self.core.residual[i].astype(np.float32)
        return self.core.step(obs, dones), rewards, dones, infos
