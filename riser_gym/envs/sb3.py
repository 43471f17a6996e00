"""Stable-Baselines3 ``VecEnv`` adapter on the batched riser-vessel task.

SB3 trains on a ``VecEnv``; wrapping single envs in ``DummyVecEnv`` steps them one by one in
Python. :class:`RiserVesselSB3VecEnv` steps the whole batch in one simulator call instead,
with SB3's semantics: an env that ends is reset in the same step, its last observation is in
``infos[i]["terminal_observation"]``, and ``infos[i]["TimeLimit.truncated"]`` says whether
the end was the time limit alone. It matches ``DummyVecEnv`` of ``gym.make(id)`` step for
step (same seeds, same kwargs). Wrap it in ``VecMonitor`` for episode statistics.

``action_repeat=k`` is the agent's side of a longer decision period: one ``step`` holds the
action for ``k`` control periods of the task (the env's own 0.1 s steps, rewards and sensors
are unchanged), returns the observation after the last of them and the sum of their rewards;
an env that ends within the ``k`` periods stops there (the rest of the batch steps on) and is
reset as usual. The cost parts in ``info`` are the sums over the periods, the other entries
those of the last period. An episode's total reward, the benchmark's score, is the same sum of
0.1 s rewards as without repeat. With ``action_ramp=True`` the action is not held but ramped:
period ``i`` of ``k`` applies ``start + (action - start) i / k``, ``start`` the previous agent
step's action (zero at an episode's start), a first-order hold that reaches the agent's action
at the end of its interval; the rate cost of a change is then spread over ``k`` periods
(``k`` times less than a held step's).

Importing this module imports stable-baselines3 (and torch); ``import riser_gym`` does not.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from riser_gym.checks import check_boolean, check_integer
from riser_gym.envs.riser_env import action_space, observation_space
from riser_gym.envs.task import COST_KEYS, INFO_KEYS, RiserTask, TaskConfig
from riser_gym.envs.vector import seeded_generators

__all__ = ["RiserVesselSB3VecEnv", "make_sb3_vec_env"]


class RiserVesselSB3VecEnv(VecEnv):
    """``num_envs`` riser-vessel tasks as an SB3 ``VecEnv`` (one batched step per call).

    Args:
        num_envs: batch size.
        max_episode_steps: time limit in steps (the registered 1000 by default).
        render_mode: ``None`` or ``"rgb_array"``.
        action_repeat: control periods per agent step (module docstring), >= 1.
        action_ramp: ramp each action in from the previous one over its periods instead of
            holding it (module docstring; needs ``action_repeat`` > 1).
        **task_kwargs: the single env's keyword arguments (:class:`TaskConfig`).
    """

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = 1000,
        render_mode: str | None = None,
        action_repeat: int = 1,
        action_ramp: bool = False,
        **task_kwargs: Any,
    ) -> None:
        check_integer("num_envs", num_envs, 1)
        check_integer("action_repeat", action_repeat, 1)
        if check_boolean("action_ramp", action_ramp) and action_repeat == 1:
            raise ValueError("action_ramp needs action_repeat > 1 (a ramp over one period is a held action)")
        self.action_repeat = int(action_repeat)
        self.action_ramp = bool(action_ramp)
        self._ramp_start = np.zeros((int(num_envs), 3))
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.config = TaskConfig(**task_kwargs, max_episode_steps=max_episode_steps)
        self.task = RiserTask(int(num_envs), self.config)
        self._generators = seeded_generators(int(num_envs), None)
        self._actions: np.ndarray | None = None
        self._renderer = None
        super().__init__(int(num_envs), observation_space(), action_space())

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
        self._ramp_start[:] = 0.0
        self.reset_infos = _info_list(info, range(self.num_envs))
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def _period_action(self, target: np.ndarray, period: int) -> np.ndarray:
        """The action of ``period`` (1 to ``action_repeat``) of this agent step: held, or ramped
        towards ``target`` (the agent's action, clipped)."""
        if not self.action_ramp:
            return self._actions
        return self._ramp_start + (target - self._ramp_start) * (period / self.action_repeat)

    def _repeated_step(self):
        """``action_repeat`` task steps under the held (or ramped) action; each env stops where it ends."""
        target = self.task.check_action(self._actions).clip(-1.0, 1.0) if self.action_ramp else None
        obs, reward, terminated, truncated, info = self.task.step(self._period_action(target, 1), self._generators)
        if self.action_repeat == 1:
            return obs, reward, terminated, truncated, info
        reward = reward.copy()
        info = {key: np.array(value, copy=True) for key, value in info.items()}
        done = terminated | truncated
        for period in range(2, self.action_repeat + 1):
            if done.all():
                break
            live = ~done
            skip = done if done.any() else None
            step = self.task.step(self._period_action(target, period), self._generators, skip=skip)
            if skip is None:  # every env steps on: the period's arrays whole, no masks
                obs, terminated, truncated = step[0], step[2], step[3]
                reward += step[1]
                for key, value in step[4].items():
                    if key in COST_KEYS:
                        info[key] += value
                    else:
                        info[key] = value
                done = terminated | truncated
                continue
            obs[live] = step[0][live]
            reward[live] += step[1][live]
            terminated[live], truncated[live] = step[2][live], step[3][live]
            for key, value in step[4].items():
                if key in COST_KEYS:
                    info[key][live] += value[live]
                else:
                    info[key][live] = value[live]
            done |= live & (terminated | truncated)
        if self.action_ramp:
            self._ramp_start = target
        return obs, reward, terminated, truncated, info

    def step_wait(self):
        obs, reward, terminated, truncated, info = self._repeated_step()
        dones = terminated | truncated
        infos = _info_list(info, range(self.num_envs))
        time_limit = truncated & ~terminated
        for e in range(self.num_envs):
            infos[e]["TimeLimit.truncated"] = bool(time_limit[e])
        if dones.any():
            ids = np.flatnonzero(dones)
            reset_obs, reset_info = self.task.reset(ids, self._generators)
            self._ramp_start[ids] = 0.0
            for row, e in enumerate(ids):
                infos[e]["terminal_observation"] = obs[e].copy()
                self.reset_infos[e] = _info_list(reset_info, [row])[0]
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
        if "action_ramp" not in state:  # pickled before the ramp existed (a held action)
            self.action_ramp = False
            self._ramp_start = np.zeros((self.num_envs, 3))


#: Info entries that are ``(3,)`` arrays per env.
_VECTOR_KEYS = ("top_displacement", "top_slope", "force")


def _info_list(info: dict, rows) -> list[dict]:
    """Per-env info dicts (plain Python values, ``(3,)`` arrays for :data:`_VECTOR_KEYS`) from
    the task's batched info."""
    rows = list(rows)
    names = [key for key in INFO_KEYS if key not in _VECTOR_KEYS] + list(_VECTOR_KEYS)
    columns = [info[key][rows].tolist() for key in INFO_KEYS if key not in _VECTOR_KEYS]
    columns += [list(info[key][rows]) for key in _VECTOR_KEYS]  # rows of fresh arrays
    return [dict(zip(names, values, strict=True)) for values in zip(*columns, strict=True)]


def make_sb3_vec_env(env_id: str = "RiserVessel3D-v1", num_envs: int = 1, **kwargs: Any) -> RiserVesselSB3VecEnv:
    """The SB3 adapter for a registered id, with its registered kwargs and time limit."""
    spec = gym.spec(env_id.split(":")[-1])
    options = {**spec.kwargs, **kwargs}
    options.setdefault("max_episode_steps", spec.max_episode_steps)
    return RiserVesselSB3VecEnv(num_envs=num_envs, **options)
