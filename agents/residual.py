"""Residual RL on top of the paper's adaptive law, as an SB3 ``VecEnvWrapper``.

The agent's action ``a`` in ``[-1, 1]^3`` is a correction added to the base law's force:

    force = clip(adaptive_law(obs) + alpha * u_max * a, -u_max, u_max)

In action units (``action = force / u_max``) that is ``clip(base_action + alpha * a, -1, 1)``.
The base law's adaptive states (M_hat, D_hat) advance inside the wrapper once per step, on
the same observation the env returns, and reset where an episode starts, exactly as when
the base law runs alone; so with ``alpha = 0`` (or a policy that outputs zeros) the rollout
is the adaptive baseline's, bit for bit. The agent observes ``[obs, base_action]``: what the
sensors see and what the base law is about to do.

Optional action smoothing (``smoothing = beta`` in [0, 1)): the correction applied is a
first-order low-pass of the agent's actions, ``c_k = beta c_{k-1} + (1 - beta) a_k`` (``c = 0``
at each episode start), so that noisy observations (the random task's sensors) do not become
step-to-step force changes, which the reward's rate cost charges. The filter state ``c_{k-1}``
is then observed too: ``[obs, base_action, c_{k-1}]``.
"""

from __future__ import annotations

import copy

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from baselines.adaptive import AdaptiveRobustController
from baselines.base import BoundaryPolicy

__all__ = ["ResidualVecEnv"]


class ResidualVecEnv(VecEnvWrapper):
    """Learn a correction on top of a model-based base law (the adaptive law by default).

    Args:
        venv: an SB3 VecEnv of a riser task (the native batch adapter or a DummyVecEnv).
        alpha: size of the correction as a fraction of the force limits, in [0, 1].
        base: the base law; ``None`` is :class:`AdaptiveRobustController` read from ``venv``.
    """

    def __init__(
        self, venv: VecEnv, alpha: float = 0.2, base: BoundaryPolicy | None = None, smoothing: float = 0.0
    ) -> None:
        if isinstance(alpha, bool) or not isinstance(alpha, (int, float)) or not 0.0 <= alpha <= 1.0:
            raise ValueError(f"alpha must be a number in [0, 1], got {alpha!r}")
        if isinstance(smoothing, bool) or not isinstance(smoothing, (int, float)) or not 0.0 <= smoothing < 1.0:
            raise ValueError(f"smoothing must be a number in [0, 1), got {smoothing!r}")
        self.alpha = float(alpha)
        self.smoothing = float(smoothing)
        self.base = AdaptiveRobustController.from_env(venv) if base is None else base
        inner = venv.observation_space
        extra = 6 if self.smoothing > 0.0 else 3
        low = np.concatenate([inner.low, -np.ones(extra, dtype=np.float32)]).astype(np.float32)
        high = np.concatenate([inner.high, np.ones(extra, dtype=np.float32)]).astype(np.float32)
        observation_space = spaces.Box(low, high, dtype=np.float32)
        action_space = spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        super().__init__(venv, observation_space=observation_space, action_space=action_space)
        self._base_action = np.zeros((self.num_envs, 3), dtype=np.float32)
        self._correction = np.zeros((self.num_envs, 3))

    def _augment(self, obs: np.ndarray, base_action: np.ndarray, correction: np.ndarray | None = None) -> np.ndarray:
        parts = [obs, base_action]
        if self.smoothing > 0.0:
            parts.append(self._correction if correction is None else correction)
        return np.concatenate(parts, axis=-1).astype(np.float32)

    def reset(self) -> np.ndarray:
        obs = self.venv.reset()
        self.base.reset(num_envs=self.num_envs)
        self._correction[:] = 0.0
        self._base_action, _ = self.base.predict(obs)
        return self._augment(obs, self._base_action)

    def step_async(self, actions: np.ndarray) -> None:
        actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 3)
        if not np.all(np.isfinite(actions)):
            raise ValueError("residual action must be finite (got NaN or inf)")
        self._residual = np.clip(actions, -1.0, 1.0)
        self._correction = self.smoothing * self._correction + (1.0 - self.smoothing) * self._residual
        env_action = np.clip(self._base_action + self.alpha * self._correction, -1.0, 1.0)
        self.venv.step_async(env_action.astype(np.float32))

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        done_ids = np.flatnonzero(dones)
        if len(done_ids):
            # the terminal observation's base action, without touching the live law's state
            peek = copy.deepcopy(self.base)
            terminal = obs.copy()
            for i in done_ids:
                terminal[i] = infos[i]["terminal_observation"]
            terminal_action, _ = peek.predict(terminal)
            for i in done_ids:
                infos[i]["terminal_observation"] = self._augment(terminal[i], terminal_action[i], self._correction[i])
            self._correction[done_ids] = 0.0
        for i in range(self.num_envs):
            infos[i]["base_action"] = self._base_action[i].copy()
            infos[i]["residual_action"] = self._residual[i].astype(np.float32)
        self._base_action, _ = self.base.predict(obs, episode_start=dones)
        return self._augment(obs, self._base_action), rewards, dones, infos
