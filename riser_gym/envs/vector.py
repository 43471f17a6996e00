"""The native vector env: ``num_envs`` riser-vessel tasks stepped in one batched simulator call."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from riser_gym.envs.riser_env import RiserVesselEnv, action_space, observation_space
from riser_gym.envs.task import INFO_KEYS, RiserTask, TaskConfig

__all__ = ["RiserVesselVectorEnv", "seeded_generators"]


def seeded_generators(num_envs: int, seed) -> list[np.random.Generator]:
    """One generator per env, seeded as ``SyncVectorEnv`` seeds its envs.

    ``seed`` is ``None`` (fresh entropy for each), an int (env ``i`` gets ``seed + i``) or a
    list of ``num_envs`` ints or ``None``.
    """
    if seed is None or isinstance(seed, (int, np.integer)):
        seeds = [None if seed is None else int(seed) + i for i in range(num_envs)]
    else:
        seeds = list(seed)
        if len(seeds) != num_envs:
            raise ValueError(f"seed as a list must have length num_envs={num_envs}, got {len(seeds)}")
    return [seeding.np_random(s)[0] for s in seeds]


class RiserVesselVectorEnv(VectorEnv):
    """``num_envs`` independent :class:`RiserVesselEnv` tasks on one batched simulator.

    Steps match a ``SyncVectorEnv`` of single envs made with the same kwargs and seeds, with
    Gymnasium's default ``NEXT_STEP`` autoreset: the step after an env terminates or truncates
    resets it (its action is ignored, its reward is 0 and its ``info`` is the reset's). Env ``i``
    draws its randomness from its own generator, seeded ``seed + i``.

    Args:
        num_envs: batch size.
        max_episode_steps: time limit in steps (``gym.make_vec`` passes the registered 1000).
        render_mode: ``None`` or ``"rgb_array"`` (``render()`` returns one frame per env).
        **task_kwargs: the single env's keyword arguments (:class:`TaskConfig`).

    ``info`` holds, for each key of the single env's info, a ``(num_envs, ...)`` array and the
    all-true mask ``"_" + key`` (every env reports every key, at steps and at resets alike).
    """

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = 1000,
        render_mode: str | None = None,
        **task_kwargs: Any,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        self.config = TaskConfig(**task_kwargs, max_episode_steps=max_episode_steps)
        self.task = RiserTask(self.num_envs, self.config)
        self.single_observation_space = observation_space()
        self.single_action_space = action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.config.control_dt}
        self._generators = seeded_generators(self.num_envs, None)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._all_envs = np.arange(self.num_envs)
        self._mask = np.ones(self.num_envs, dtype=bool)
        self._observation = np.zeros(self.observation_space.shape, dtype=np.float32)
        self._renderer = None

    def reset(self, *, seed=None, options: dict | None = None):
        """Reset every env, or those of ``options["reset_mask"]`` (the others keep their last
        observation, as in ``SyncVectorEnv``); ``seed`` as in ``SyncVectorEnv``."""
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            ids = self._all_envs
            if seed is not None:
                self._generators = seeded_generators(self.num_envs, seed)
        else:
            mask = np.asarray(mask)
            if mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({self.num_envs},)")
            ids = np.flatnonzero(mask)
            if seed is not None:
                fresh = seeded_generators(self.num_envs, seed)
                for e in ids:
                    self._generators[e] = fresh[e]
        obs, info = self.task.reset(ids, self._generators, options)
        self._autoreset[ids] = False
        if mask is None:
            self._observation = obs
            return obs.copy(), self._masked(info, self._mask)
        self._observation = self._observation.copy()
        self._observation[ids] = obs
        return self._observation.copy(), self._masked(_scatter(info, ids, self.num_envs), mask)

    def step(self, actions):
        skip = self._autoreset if self._autoreset.any() else None
        obs, reward, terminated, truncated, info = self.task.step(actions, self._generators, skip)
        if skip is not None:  # NEXT_STEP autoreset: these envs start over instead of stepping
            ids = np.flatnonzero(skip)
            obs[ids], reset_info = self.task.reset(ids, self._generators)
            reward[ids], terminated[ids], truncated[ids] = 0.0, False, False
            for key in INFO_KEYS:
                info[key][ids] = reset_info[key]
        self._autoreset = terminated | truncated
        self._observation = obs
        return obs.copy(), reward, terminated, truncated, self._masked(info, self._mask)

    @staticmethod
    def _masked(info: dict, mask: np.ndarray) -> dict:
        """Gymnasium's vector info: each key's array and its ``"_" + key`` mask (one shared copy)."""
        mask = mask.copy()
        out = {}
        for key in INFO_KEYS:
            out[key] = info[key]
            out["_" + key] = mask
        return out

    def render(self):
        if self.render_mode is None:
            return None
        if self._renderer is None:
            from riser_gym.envs.render import RiserRenderer

            self._renderer = RiserRenderer(self.task.sim.s, self.config.displacement_limit)
        field = self.task.sim.displacement
        times = self.task.sim.t
        return tuple(self._renderer.draw(field[e], float(times[e])) for e in range(self.num_envs))

    def close_extras(self, **kwargs: Any) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_renderer"] = None
        return state


def _scatter(info: dict, ids: np.ndarray, num_envs: int) -> dict:
    """A batched info for ``ids`` spread onto ``num_envs`` rows (other rows zero or empty)."""
    out = {}
    for key in INFO_KEYS:
        value = info[key]
        full = np.zeros((num_envs, *value.shape[1:]), dtype=value.dtype)
        if value.dtype == object:
            full[:] = None
        full[ids] = value
        out[key] = full
    return out


# The single env documents the task; the vector env is the same task, batched.
RiserVesselVectorEnv.__doc__ += "\n    Task:\n" + (RiserVesselEnv.__doc__ or "")
