"""The native vector env: ``num_envs`` riser-vessel tasks stepped in one batched simulator call."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from riser_gym.checks import check_integer
from riser_gym.envs.riser_env import RiserVesselEnv, action_space, observation_space
from riser_gym.envs.task import INFO_KEYS, RiserTask, TaskConfig

__all__ = ["VECTOR_INFO_KEYS", "RiserVesselVectorEnv", "any_true", "seeded_generators"]

#: The vector env's info keys: the single env's (all numeric).
VECTOR_INFO_KEYS = INFO_KEYS
#: Each info key with the key of its mask.
_MASK_KEYS = tuple((key, "_" + key) for key in VECTOR_INFO_KEYS)


def any_true(mask: np.ndarray) -> bool:
    """Whether a bool mask has a true entry: ``mask.any()``, at a fraction of its cost on a
    batch-sized mask (the method runs through numpy's Python-level reductions)."""
    return np.count_nonzero(mask) > 0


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

    Steps match a ``SyncVectorEnv`` of single envs made with the same kwargs, seeds and
    ``autoreset_mode`` (Gymnasium's three, ``gym.make_vec(id, n, autoreset_mode=...)``):

    - ``NEXT_STEP`` (the default): the step after an env terminates or truncates resets it (its
      action is ignored, its reward is 0 and its ``info`` is the reset's);
    - ``SAME_STEP``: an env that ends is reset in the same step; the step returns the reset's
      observation and info, with the ended episode's last observation and info in
      ``info["final_obs"]`` and ``info["final_info"]`` (masks ``"_final_obs"``, ``"_final_info"``);
    - ``DISABLED``: no autoreset; reset ended envs with ``reset(options={"reset_mask": m})``
      (stepping an ended env is an error).

    Env ``i`` draws its randomness from its own generator, seeded ``seed + i``.

    Args:
        num_envs: batch size.
        max_episode_steps: time limit in steps (``gym.make_vec`` passes the registered 1000).
        render_mode: ``None`` or ``"rgb_array"`` (``render()`` returns one frame per env).
        autoreset_mode: a ``gymnasium.vector.AutoresetMode`` or its value (``"NextStep"``,
            ``"SameStep"``, ``"Disabled"``).
        **task_kwargs: the single env's keyword arguments (:class:`TaskConfig`).

    ``info`` holds, for each key of :data:`VECTOR_INFO_KEYS` (the single env's, all numeric), a
    ``(num_envs, ...)`` array and its mask ``"_" + key`` (every env reports every key, at steps
    and at resets alike). The batch is one object: ``get_attr``/``call`` give its attribute (or
    the result of calling it) once per env, and ``set_attr`` sets it for the whole batch.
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
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        **task_kwargs: Any,
    ) -> None:
        try:
            autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError:
            allowed = [mode.value for mode in AutoresetMode]
            message = f"autoreset_mode must be an AutoresetMode or one of {allowed}, got {autoreset_mode!r}"
            raise ValueError(message) from None
        check_integer("num_envs", num_envs, 1)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        self.config = TaskConfig(**task_kwargs, max_episode_steps=max_episode_steps)
        self.task = RiserTask(self.num_envs, self.config)
        self.single_observation_space = observation_space(self.config)
        self.single_action_space = action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.autoreset_mode = autoreset_mode
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.config.control_dt, "autoreset_mode": autoreset_mode}
        self._generators = seeded_generators(self.num_envs, None)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._all_envs = np.arange(self.num_envs)
        self._mask = np.ones(self.num_envs, dtype=bool)
        self._observation = np.zeros(self.observation_space.shape, dtype=np.float32)
        self._renderer = None

    def reset(self, *, seed=None, options: dict | None = None):
        """Reset every env, or those of ``options["reset_mask"]`` (the others keep their last
        observation, as in ``SyncVectorEnv``); ``seed`` as in ``SyncVectorEnv``."""
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"options must be a dict or None, got {type(options).__name__}")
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
        mode = self.autoreset_mode
        if mode == AutoresetMode.DISABLED and any_true(self._autoreset):
            raise ValueError(
                f"envs {np.flatnonzero(self._autoreset).tolist()} have ended: with autoreset_mode "
                "DISABLED, reset them first (reset(options={'reset_mask': mask}))"
            )
        skip = self._autoreset if mode == AutoresetMode.NEXT_STEP and any_true(self._autoreset) else None
        obs, reward, terminated, truncated, info = self.task.step(actions, self._generators, skip)
        if skip is not None:  # NEXT_STEP autoreset: these envs start over instead of stepping
            ids = np.flatnonzero(skip)
            obs[ids], reset_info = self.task.reset(ids, self._generators)
            reward[ids], terminated[ids], truncated[ids] = 0.0, False, False
            for key in INFO_KEYS:
                info[key][ids] = reset_info[key]
        ended = terminated | truncated
        final = None
        if mode == AutoresetMode.SAME_STEP and any_true(ended):  # reset now; the ended episode goes in info
            ids = np.flatnonzero(ended)
            final = (obs.copy(), {key: np.array(value, copy=True) for key, value in info.items()}, ids)
            obs[ids], reset_info = self.task.reset(ids, self._generators)
            for key in INFO_KEYS:
                info[key][ids] = reset_info[key]
            ended = np.zeros_like(ended)
        self._autoreset = ended
        self._observation = obs
        out = self._masked(info, self._mask)
        if final is not None:
            final_obs, final_info, ids = final
            mask = np.zeros(self.num_envs, dtype=bool)
            mask[ids] = True
            out["final_obs"] = np.where(mask[:, None], final_obs, 0.0).astype(obs.dtype)
            out["_final_obs"] = mask
            out["final_info"] = self._masked(_scatter(final_info, ids, self.num_envs, rows_of_all=True), mask)
            out["_final_info"] = mask.copy()
        return obs.copy(), reward, terminated, truncated, out

    @staticmethod
    def _masked(info: dict, mask: np.ndarray) -> dict:
        """Gymnasium's vector info: each key's array and its ``"_" + key`` mask (one shared copy)."""
        mask = mask.copy()
        out = {}
        for key, mask_key in _MASK_KEYS:
            out[key] = info[key]
            out[mask_key] = mask
        return out

    # The batch has no sub-env objects: an attribute is the batch's own, the same for every env.
    def get_attr(self, name: str) -> tuple:
        return tuple(getattr(self, name) for _ in range(self.num_envs))

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple:
        value = getattr(self, name)
        result = value(*args, **kwargs) if callable(value) else value
        return tuple(result for _ in range(self.num_envs))

    def set_attr(self, name: str, values: Any) -> None:
        if isinstance(values, (list, tuple)):
            if len(values) != self.num_envs:
                raise ValueError(f"set_attr takes one value or num_envs={self.num_envs} values, got {len(values)}")
            if any(v is not values[0] and v != values[0] for v in values[1:]):
                raise ValueError("RiserVesselVectorEnv sets attributes on the whole batch: the values must be equal")
            values = values[0]
        setattr(self, name, values)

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


def _scatter(info: dict, ids: np.ndarray, num_envs: int, rows_of_all: bool = False) -> dict:
    """A batched info for ``ids`` spread onto ``num_envs`` rows (other rows zero or empty);
    with ``rows_of_all`` the info already has ``num_envs`` rows and only ``ids`` are kept."""
    out = {}
    for key in INFO_KEYS:
        value = info[key][ids] if rows_of_all else info[key]
        full = np.zeros((num_envs, *value.shape[1:]), dtype=value.dtype)
        if value.dtype == object:
            full[:] = None
        full[ids] = value
        out[key] = full
    return out


# The single env documents the task; the vector env is the same task, batched.
RiserVesselVectorEnv.__doc__ += "\n    Task:\n" + (RiserVesselEnv.__doc__ or "")
