"""Stable-Baselines3 ``VecEnv`` adapter on the batched riser-vessel task.

SB3 trains on a ``VecEnv``; wrapping single envs in ``DummyVecEnv`` steps them one by one in
Python. :class:`RiserVesselSB3VecEnv` steps the whole batch in one simulator call instead,
with SB3's semantics: an env that ends is reset in the same step, its last observation is in
``infos[i]["terminal_observation"]``, and ``infos[i]["TimeLimit.truncated"]`` says whether
the end was the time limit alone. It matches ``DummyVecEnv`` of ``gym.make(id)`` step for
step (same seeds, same kwargs). Wrap it in ``VecMonitor`` for episode statistics.

SB3's ``VecEnv`` returns one info dict per env, built in Python every step: at 64 envs, 64 dicts
of 13 entries, three of them ``(3,)`` arrays, are most of what the adapter adds to the
simulator. ``info_keys`` names the task's entries the per-env dicts carry (every key of
:data:`~riser_gym.envs.task.INFO_KEYS` by default, as ``DummyVecEnv``'s); ``"TimeLimit.truncated"``
and ``"terminal_observation"`` are always there. Training asks for what it reads
(:func:`agents.factory.make_vec_env`): SB3's learners and the episode monitor read none of the
task's entries. Every entry of every env stays in :attr:`RiserVesselSB3VecEnv.batch_info`, the
task's batched info of the last reset or step.

Agent-side transforms (an agent that decides every ``k`` periods, a bounded or an observed
action) are wrappers of this adapter (:mod:`riser_gym.envs.sb3_transforms`), not its own:
``make_sb3_vec_env(..., action_repeat=k, action_ramp=...)`` returns the adapter wrapped.

Importing this module imports stable-baselines3 (and torch); ``import riser_gym`` does not.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from riser_gym.checks import check_boolean, check_integer
from riser_gym.envs.riser_env import action_space, observation_space
from riser_gym.envs.task import INFO_KEYS, RiserTask, TaskConfig
from riser_gym.envs.vector import any_true, seeded_generators
from riser_gym.registration import made_kwargs

__all__ = ["RiserVesselSB3VecEnv", "make_sb3_vec_env"]


class RiserVesselSB3VecEnv(VecEnv):
    """``num_envs`` riser-vessel tasks as an SB3 ``VecEnv`` (one batched step per call).

    Args:
        num_envs: batch size.
        max_episode_steps: time limit in steps (the registered 1000 by default).
        render_mode: ``None`` or ``"rgb_array"``.
        info_keys: the task's info entries each env's info dict carries (names of
            :data:`~riser_gym.envs.task.INFO_KEYS`; ``None``: all of them, as ``DummyVecEnv``'s).
        **task_kwargs: the single env's keyword arguments (:class:`TaskConfig`).
    """

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = 1000,
        render_mode: str | None = None,
        info_keys: Sequence[str] | None = None,
        **task_kwargs: Any,
    ) -> None:
        check_integer("num_envs", num_envs, 1)
        self.info_keys = check_info_keys(info_keys)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.config = TaskConfig(**task_kwargs, max_episode_steps=max_episode_steps)
        self.task = RiserTask(int(num_envs), self.config)
        self._generators = seeded_generators(int(num_envs), None)
        self._actions: np.ndarray | None = None
        #: The task's info of the last reset or step, batched: each key's array, one row per env
        #: (an env reset within the step has its ended episode's row). Replaced, not updated,
        #: by the next step.
        self.batch_info: dict[str, np.ndarray] = {}
        #: Functions called with the ids of the envs that a step ended, before they are reset:
        #: their episode's last state is still in ``task`` (a wrapper that reads the state, such as
        #: a privileged critic's, extends their terminal observations with it).
        self.episode_end_hooks: list = []
        self._renderer = None
        super().__init__(int(num_envs), observation_space(self.config), action_space())

    # ------------------------------------------------------------------ VecEnv API
    def reset(self):
        fresh = seeded_generators(self.num_envs, self._seeds)
        for e, seed in enumerate(self._seeds):
            if seed is not None:
                self._generators[e] = fresh[e]
        options = self._options[0] if self._options and self._options[0] else None
        if any(o != self._options[0] for o in self._options):
            raise ValueError("RiserVesselSB3VecEnv takes the same reset options for every env")
        obs, info = self.task.reset(np.arange(self.num_envs), self._generators, options)
        self.batch_info = info
        self.reset_infos = _info_dicts(self.info_keys, False)(info)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        return self.finish_step(*self.task.step(self._actions, self._generators))

    def finish_step(self, obs, reward, terminated, truncated, info):
        """SB3's step result of the task's batched one: the envs that ended are reset, their
        last observation and the time-limit flag in their infos."""
        dones = terminated | truncated
        self.batch_info = info
        infos = _info_dicts(self.info_keys, True)(info, (truncated & ~terminated).tolist())
        if any_true(dones):
            ids = np.flatnonzero(dones)
            for hook in self.episode_end_hooks:
                hook(ids)
            reset_obs, reset_info = self.task.reset(ids, self._generators)
            for e, reset_info_e in zip(ids.tolist(), _info_dicts(self.info_keys, False)(reset_info), strict=True):
                infos[e]["terminal_observation"] = obs[e].copy()
                self.reset_infos[e] = reset_info_e
            obs[ids] = reset_obs
        return obs, reward.astype(np.float32), dones, infos

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def get_images(self):
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        if self._renderer is None:
            from riser_gym.envs.render import RiserRenderer

            self._renderer = RiserRenderer(self.task.sim.s, self.config.displacement_limit)
        field, times = self.task.sim.displacement, self.task.sim.t
        return [self._renderer.draw(field[e], float(times[e])) for e in range(self.num_envs)]

    # The batch has no sub-env objects: attributes are the batch's own, one per index.
    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        if len(list(self._get_indices(indices))) != self.num_envs:
            raise ValueError("RiserVesselSB3VecEnv sets attributes on the whole batch only")
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs):
        raise NotImplementedError(
            "RiserVesselSB3VecEnv has no per-env objects to call methods on; use its task attribute"
        )

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_renderer"] = None
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)


#: Info entries that are ``(3,)`` arrays per env; the others are plain Python numbers.
_VECTOR_KEYS = ("top_displacement", "top_slope", "force")


def check_info_keys(info_keys: Sequence[str] | None) -> tuple[str, ...]:
    """``info_keys`` as a tuple in :data:`INFO_KEYS`' order (``None``: all of them); a
    ``ValueError`` naming the allowed keys for anything else."""
    if info_keys is None:
        return INFO_KEYS
    if isinstance(info_keys, str) or not all(isinstance(key, str) for key in info_keys):
        raise ValueError(f"info_keys must be a sequence of names of {list(INFO_KEYS)} or None, got {info_keys!r}")
    unknown = sorted(set(info_keys) - set(INFO_KEYS))
    if unknown:
        raise ValueError(f"info_keys must be names of {list(INFO_KEYS)}, got unknown {unknown}")
    return tuple(key for key in INFO_KEYS if key in info_keys)


@functools.cache
def _info_dicts(names: tuple[str, ...], step: bool):
    """A function of the task's batched info (and, for a ``step``, the time-limit flags as a
    list) to one dict per env: ``names``' entries, as plain Python numbers or fresh ``(3,)``
    arrays (:data:`_VECTOR_KEYS`), then ``"TimeLimit.truncated"`` for a step. Built as a dict
    display, which CPython fills in one go: about half the time of ``dict(zip(...))``."""
    keys = (*names, "TimeLimit.truncated") if step else names
    if not keys:
        source = "def dicts(info):\n    return [{} for _ in range(len(info['time']))]"
    else:
        columns = [f"list(info[{key!r}].copy())" if key in _VECTOR_KEYS else f"info[{key!r}].tolist()" for key in names]
        values = "".join(f"v{i}, " for i in range(len(keys)))  # a trailing comma: one key unpacks too
        display = ", ".join(f"{key!r}: v{i}" for i, key in enumerate(keys))
        arguments = "info, flags" if step else "info"
        source = (
            f"def dicts({arguments}):\n"
            f"    return [{{{display}}} for {values}in zip({', '.join(columns + ['flags'] * step)}, strict=True)]"
        )
    namespace: dict = {}
    exec(source, namespace)
    return namespace["dicts"]


def make_sb3_vec_env(
    env_id: str = "RiserVessel3D-v1",
    num_envs: int = 1,
    action_repeat: int = 1,
    action_ramp: bool = False,
    info_keys: Sequence[str] | None = None,
    **kwargs: Any,
) -> VecEnv:
    """The SB3 adapter for a registered id, with its registered kwargs and time limit (and
    ``info_keys``, :class:`RiserVesselSB3VecEnv`'s); with ``action_repeat`` > 1 (and
    ``action_ramp``) wrapped in :class:`riser_gym.envs.sb3_transforms.ActionRepeatVecEnv`."""
    options = made_kwargs(env_id, kwargs)
    check_integer("action_repeat", action_repeat, 1)
    if check_boolean("action_ramp", action_ramp) and action_repeat == 1:
        raise ValueError("action_ramp needs action_repeat > 1 (a ramp over one period is a held action)")
    venv = RiserVesselSB3VecEnv(num_envs=num_envs, info_keys=info_keys, **options)
    if action_repeat == 1:
        return venv
    from riser_gym.envs.sb3_transforms import ActionRepeatVecEnv

    return ActionRepeatVecEnv(venv, action_repeat, action_ramp)
