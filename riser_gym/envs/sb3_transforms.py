"""The SB3 shells of the agent-side transforms of :mod:`riser_gym.wrappers`: a ``VecEnv``
wrapper and a policy form of each, on the same batched core as the Gymnasium wrapper.

The ``VecEnv`` wrappers are what ``train.py`` trains on; the policy forms run a policy trained
under a transform on the plain 0.1 s task (SB3's ``predict`` protocol, per env of a batch):
evaluation runs an agent of ``action_repeat = k`` this way (:class:`ActionRepeatPolicy`), so that
every policy is scored on the same task. A test runs the three forms of each transform against
each other. Importing this module imports stable-baselines3.
"""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from riser_gym.checks import check_integer
from riser_gym.envs.sb3 import RiserVesselSB3VecEnv
from riser_gym.envs.task import COST_KEYS
from riser_gym.wrappers import (
    ActionRepeatCore,
    PreviousActionCore,
    check_action_scale,
    previous_action_space,
    scale_action,
)

__all__ = [
    "ActionRepeatPolicy",
    "ActionRepeatVecEnv",
    "ActionScalePolicy",
    "ActionScaleVecEnv",
    "PreviousActionPolicy",
    "PreviousActionVecEnv",
]


class ActionRepeatVecEnv(VecEnvWrapper):
    """One step holds (or ramps in) the agents' actions for ``repeat`` control periods of the
    batched adapter (:class:`ActionRepeatCore`); an env that ends within them stops there while
    the rest of the batch steps on, and is reset as usual.

    It wraps the adapter itself (:class:`RiserVesselSB3VecEnv`): it steps the adapter's task,
    period by period, and hands the agent step's result to the adapter's autoreset."""

    def __init__(self, venv: VecEnv, repeat: int, ramp: bool = False) -> None:
        if not isinstance(venv, RiserVesselSB3VecEnv):
            raise TypeError(f"ActionRepeatVecEnv wraps the batched adapter itself, got {type(venv).__name__}")
        super().__init__(venv)
        self.core = ActionRepeatCore(repeat, ramp, venv.num_envs, venv.action_space.shape[0])
        self._actions: np.ndarray | None = None

    @property
    def repeat(self) -> int:
        return self.core.repeat

    @property
    def ramp(self) -> bool:
        return self.core.ramp

    def reset(self) -> np.ndarray:
        obs = self.venv.reset()
        self.core.reset()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        adapter, core = self.venv, self.core
        task, generators = adapter.task, adapter._generators
        if core.ramp:
            core.decide(task.check_action(self._actions).clip(-1.0, 1.0))

        def action(period: int):
            return core.action(period) if core.ramp else self._actions  # a held action: the task checks it

        obs, reward, terminated, truncated, info = task.step(action(1), generators)
        if core.repeat > 1:
            reward = reward.copy()
            info = {key: np.array(value, copy=True) for key, value in info.items()}
            done = terminated | truncated
            for period in range(2, core.repeat + 1):
                if done.all():
                    break
                live = ~done
                skip = done if done.any() else None
                step = task.step(action(period), generators, skip=skip)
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
        result = adapter.finish_step(obs, reward, terminated, truncated, info)
        core.reset(np.flatnonzero(result[2]))
        return result


class ActionRepeatPolicy:
    """A policy trained with ``action_repeat = k``, run on the plain 0.1 s task: it decides at
    an episode's start and every ``k`` steps after, and holds its action in between (or, with
    ``ramp``, ramps it in from its previous decision's, zero at an episode's start), exactly as
    :class:`ActionRepeatVecEnv` did in training. A recurrent model's memory (RecurrentPPO's
    ``(h, c)``, each ``(layers, envs, size)``) advances at an env's decisions only, as in training."""

    def __init__(self, model, repeat: int, ramp: bool = False) -> None:
        check_integer("action_repeat", repeat, 1)
        self.model, self.repeat, self.ramp = model, repeat, bool(ramp)
        self.core: ActionRepeatCore | None = None
        self._age = np.zeros(0, dtype=np.int64)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        observation = np.asarray(observation)
        n = observation.shape[0]
        first = self.core is None or len(self._age) != n
        if first:
            self.core = ActionRepeatCore(self.repeat, self.ramp and self.repeat > 1, n)
            self._age = np.zeros(n, dtype=np.int64)
        due = self._age % self.repeat == 0
        starts = np.ones(n, dtype=bool) if first else np.zeros(n, dtype=bool)
        if episode_start is not None:
            starts |= np.asarray(episode_start, dtype=bool).reshape(-1)
            due |= starts
        if due.any():
            actions, decided = self.model.predict(observation, state, episode_start, deterministic)
            if state is not None and decided is not None and not due.all():  # the others keep theirs
                decided = tuple(np.where(due[None, :, None], new, old) for new, old in zip(decided, state, strict=True))
            state = decided
            self.core.reset(starts)
            self.core.decide(np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0), due)
            self._age[due] = 0
        self._age += 1
        return self.core.action(self._age).astype(np.float32), state


class ActionScaleVecEnv(VecEnvWrapper):
    """The agent's action, clipped to ``[-1, 1]``, times ``scale`` in (0, 1] (:func:`scale_action`)."""

    def __init__(self, venv: VecEnv, scale: float) -> None:
        super().__init__(venv)
        self.scale = check_action_scale(scale)

    def reset(self) -> np.ndarray:
        return self.venv.reset()

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(scale_action(actions, self.scale))

    def step_wait(self):
        return self.venv.step_wait()


class ActionScalePolicy:
    """A policy trained under an action scale, run on the plain task: its actions scaled."""

    def __init__(self, model, scale: float) -> None:
        self.model, self.scale = model, check_action_scale(scale)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        actions, state = self.model.predict(observation, state, episode_start, deterministic)
        return scale_action(actions, self.scale), state


class PreviousActionVecEnv(VecEnvWrapper):
    """The agent's observation extended by its own previous action (:class:`PreviousActionCore`)."""

    def __init__(self, venv: VecEnv) -> None:
        space = previous_action_space(venv.observation_space, venv.action_space)
        super().__init__(venv, observation_space=space)
        self.core = PreviousActionCore(venv.num_envs, venv.action_space.shape[0])
        self._actions = self.core.previous.copy()

    def reset(self) -> np.ndarray:
        self.core.reset()
        return self.core.observe(self.venv.reset())

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = self.core.held(actions)
        self.venv.step_async(actions)

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        for e in np.flatnonzero(dones):
            if "terminal_observation" in infos[e]:
                infos[e]["terminal_observation"] = self.core.observe(infos[e]["terminal_observation"], self._actions[e])
        self.core.record(self._actions)
        self.core.reset(dones)
        return self.core.observe(obs), rewards, dones, infos


class PreviousActionPolicy:
    """A policy trained observing its previous action, run on the plain task: it is shown its
    own previous action (zero at an episode's start)."""

    def __init__(self, model) -> None:
        self.model = model
        self.core: PreviousActionCore | None = None

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        observation = np.asarray(observation)
        if self.core is None or len(self.core.previous) != len(observation):
            self.core = PreviousActionCore(len(observation))
        if episode_start is not None:
            self.core.reset(np.asarray(episode_start, dtype=bool).reshape(-1))
        actions, state = self.model.predict(self.core.observe(observation), state, episode_start, deterministic)
        self.core.record(actions)
        return actions, state
