"""Privileged (asymmetric) critics: the critic sees the simulator's true state during training, the
actor only the sensors.

Boundary sensing makes the task partially observed: the actor sees the top end's displacement,
slope and their rates; the force already in the thrusters' delay line, the riser's shape below the
top, the wake and a dropped sensor's true signal it cannot see. An actor-critic method needs the
critic only in training, where the simulator's state is at hand, so the critic may read it: the
asymmetric actor-critic of Pinto et al. 2018 ("Asymmetric actor critic for image-based robot
learning"), the standard answer to partial observability when training in simulation. The value
it learns is then a function of the state rather than of the observation history, a far easier
regression; the actor, and so the saved policy, still needs only the sensors.

* :class:`PrivilegedStateVecEnv` appends :func:`privileged_state` to every observation (above the
  agent-side observation transforms, so that the sensor part is what the actor would see anyway),
  terminal observations included (read before the adapter resets the env).
* :class:`PrivilegedActorCriticPolicy` (PPO) and :class:`PrivilegedSACPolicy` (SAC): the actor's
  features are the observation's first ``sensor_dim`` entries (:class:`SensorFeatures`), the
  critic's all of them.
* Evaluation (:class:`SensorsOnlyVecEnv`): the observation is the sensors followed by NaN in place
  of the state, so that a policy that read the state would act NaN, which the task refuses.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, MlpExtractor
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from stable_baselines3.sac.policies import Actor, SACPolicy

from agents.config import PRIVILEGED_CRITIC
from riser_gym.envs.task import OBSERVATION_BOUND

__all__ = [
    "PRIVILEGED_ALGORITHMS",
    "PRIVILEGED_NODES",
    "PrivilegedActorCriticPolicy",
    "PrivilegedSACPolicy",
    "PrivilegedStateVecEnv",
    "SensorFeatures",
    "SensorsOnlyVecEnv",
    "adapter_of",
    "privileged_layer",
    "privileged_policy",
    "privileged_state",
    "privileged_state_size",
    "trained_state_size",
]

#: Nodes of the riser whose displacement and velocity the critic sees: ten, evenly spaced from
#: the seabed (excluded: it is pinned) to the top. Enough for the first few modes' shapes, whose
#: motion carries most of the cost.
PRIVILEGED_NODES = 10


def _nodes(num_elements: int) -> np.ndarray:
    return np.round(np.linspace(0, num_elements, PRIVILEGED_NODES + 1)[1:]).astype(np.int64)


def privileged_state(task) -> np.ndarray:
    """The true state the critic sees, ``(num_envs, privileged_state_size(task))`` float32, of a
    :class:`riser_gym.envs.task.RiserTask` now, each entry scaled to order one:

    * the displacement and velocity of :data:`PRIVILEGED_NODES` nodes, ``(3, nodes)`` each, in
      units of the observation's displacement and velocity scales;
    * the exact top slope and slope rate (noise-free and fault-free), in the observation's units;
    * the elapsed share of the time limit (the value of a finite episode depends on it);
    * with VIV, the wake variable ``w`` (order one at lock-in) and its change per control period
      ``w' dt`` at the same nodes;
    * with an actuator model, the commands in its delay line (oldest first), its set point and
      its applied force, in units of the force limits;
    * with sensor faults, the sensors' bias (in units of their scale: displacement, slope).

    Every entry is clipped to the observation bound, and a lost (non-finite) state reads zero."""
    sim, config = task.sim, task.config
    scales = config.scales
    nodes = _nodes(sim.displacement.shape[-1] - 1)
    parts = [
        sim.displacement[:, :, nodes].reshape(task.num_envs, -1) / scales.displacement,
        sim.velocity[:, :, nodes].reshape(task.num_envs, -1) / scales.velocity,
        sim.top_slope / scales.slope,
        sim.top_slope_rate / scales.slope_rate,
        (task.elapsed_steps / max(config.max_episode_steps or 1, 1))[:, None],
    ]
    if config.viv is not None:
        parts += [sim.wake_variable[:, nodes], sim.wake_rate[:, nodes] * config.control_dt]
    actuator = task._actuator
    if actuator is not None:
        limits = task.force_limits
        order = (actuator.slot + np.arange(actuator.delay_periods)) % max(actuator.delay_periods, 1)
        line = actuator.delay_line[order].transpose(1, 0, 2) / limits  # (envs, periods, 3)
        parts += [line.reshape(task.num_envs, -1), actuator.set_point / limits, actuator.force / limits]
    faults = task._faults
    if faults is not None:
        sensor_scale = np.array([scales.displacement, scales.slope]).repeat(faults.bias.shape[1] // 2)
        parts.append(faults.bias / sensor_scale)
    state = np.concatenate([np.asarray(part, dtype=float) for part in parts], axis=1)
    state = np.nan_to_num(state, nan=0.0, posinf=0.0, neginf=0.0)
    return np.clip(state, -OBSERVATION_BOUND, OBSERVATION_BOUND).astype(np.float32)


def privileged_state_size(task) -> int:
    """The length of :func:`privileged_state`'s rows for ``task``."""
    return privileged_state(task).shape[1]


def trained_state_size(model) -> int:
    """The length of the state a privileged-critic ``model`` was trained with (its observation
    less the sensor part its actor reads)."""
    return int(model.observation_space.shape[0]) - int(model.policy.sensor_dim)


def adapter_of(venv: VecEnv):
    """The batched adapter at the bottom of a VecEnv stack (SB3's ``unwrapped``: its task and its
    episode-end hooks)."""
    from riser_gym.envs.sb3 import RiserVesselSB3VecEnv

    inner = venv.unwrapped
    if not isinstance(inner, RiserVesselSB3VecEnv):
        raise TypeError(f"a privileged critic needs the batched riser adapter below it, got {type(inner).__name__}")
    return inner


def _extended_space(space: gym.spaces.Box, size: int) -> gym.spaces.Box:
    if not isinstance(space, gym.spaces.Box) or len(space.shape) != 1:
        raise TypeError(f"a privileged critic extends a flat Box observation, got {space}")
    low = np.concatenate([space.low, np.full(size, -OBSERVATION_BOUND, dtype=space.dtype)])
    high = np.concatenate([space.high, np.full(size, OBSERVATION_BOUND, dtype=space.dtype)])
    return gym.spaces.Box(low=low, high=high, dtype=space.dtype)


class PrivilegedStateVecEnv(VecEnvWrapper):
    """Each observation followed by the task's :func:`privileged_state` (training: the critic's
    input). An env that ends in a step has its terminal observation extended by its state at the
    episode's end, read before the adapter resets it."""

    def __init__(self, venv: VecEnv) -> None:
        adapter = adapter_of(venv)
        self.sensor_dim = int(venv.observation_space.shape[0])
        size = privileged_state_size(adapter.task)
        super().__init__(venv, observation_space=_extended_space(venv.observation_space, size))
        self._ended: dict[int, np.ndarray] = {}
        adapter.episode_end_hooks.append(self._record_ends)

    def _record_ends(self, ids: np.ndarray) -> None:
        state = privileged_state(adapter_of(self.venv).task)
        self._ended.update((int(e), state[e]) for e in ids)

    def _extend(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, privileged_state(adapter_of(self.venv).task)], axis=1)

    def reset(self) -> np.ndarray:
        return self._extend(self.venv.reset())

    def step_wait(self):
        self._ended.clear()
        obs, rewards, dones, infos = self.venv.step_wait()
        for e in np.flatnonzero(dones):
            info = infos[e]
            if "terminal_observation" in info:
                info["terminal_observation"] = np.concatenate([info["terminal_observation"], self._ended[int(e)]])
        return self._extend(obs), rewards, dones, infos

    def close(self) -> None:
        hooks = adapter_of(self.venv).episode_end_hooks
        if self._record_ends in hooks:
            hooks.remove(self._record_ends)
        super().close()


class SensorsOnlyVecEnv(VecEnvWrapper):
    """A privileged-critic policy's evaluation env: the sensors followed by NaN where training
    had the state, the observation space the policy was trained on. The actor reads only the
    sensors (:class:`SensorFeatures`), so its actions are finite; one that read the state would
    act NaN, which the task refuses with an error."""

    def __init__(self, venv: VecEnv, size: int) -> None:
        super().__init__(venv, observation_space=_extended_space(venv.observation_space, size))
        self.size = size

    def _extend(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, np.full((len(obs), self.size), np.nan, dtype=obs.dtype)], axis=1)

    def reset(self) -> np.ndarray:
        return self._extend(self.venv.reset())

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        for e in np.flatnonzero(dones):
            info = infos[e]
            if "terminal_observation" in info:
                info["terminal_observation"] = self._extend(info["terminal_observation"][None])[0]
        return self._extend(obs), rewards, dones, infos


class SensorFeatures(BaseFeaturesExtractor):
    """The actor's features: the observation's first ``sensor_dim`` entries (the sensors and
    the agent-side transforms of them), never the privileged state after them."""

    def __init__(self, observation_space: gym.spaces.Box, sensor_dim: int) -> None:
        if not 0 < sensor_dim < observation_space.shape[0]:
            raise ValueError(f"sensor_dim must be in [1, {observation_space.shape[0] - 1}], got {sensor_dim}")
        super().__init__(observation_space, features_dim=int(sensor_dim))

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return observations[:, : self.features_dim]


class _AsymmetricMlpExtractor(torch.nn.Module):
    """SB3's ``MlpExtractor`` with an actor and a critic of different input sizes (the actor's
    network on ``sensor_dim`` features, the critic's on the whole observation)."""

    def __init__(self, actor_dim: int, critic_dim: int, net_arch, activation_fn, device) -> None:
        super().__init__()
        actor = MlpExtractor(actor_dim, net_arch=net_arch, activation_fn=activation_fn, device=device)
        critic = MlpExtractor(critic_dim, net_arch=net_arch, activation_fn=activation_fn, device=device)
        self.policy_net, self.value_net = actor.policy_net, critic.value_net
        self.latent_dim_pi, self.latent_dim_vf = actor.latent_dim_pi, critic.latent_dim_vf

    def forward_actor(self, features: torch.Tensor) -> torch.Tensor:
        return self.policy_net(features)

    def forward_critic(self, features: torch.Tensor) -> torch.Tensor:
        return self.value_net(features)


class PrivilegedActorCriticPolicy(ActorCriticPolicy):
    """PPO's ``MlpPolicy`` with a privileged critic: the actor's features are the first
    ``sensor_dim`` entries of the observation (:class:`SensorFeatures`), the critic's the whole
    observation (sensors and :func:`privileged_state`); no features are shared."""

    def __init__(self, *args, sensor_dim: int, **kwargs) -> None:
        self.sensor_dim = int(sensor_dim)
        kwargs["share_features_extractor"] = False
        super().__init__(*args, **kwargs)

    def _build_mlp_extractor(self) -> None:
        self.pi_features_extractor = SensorFeatures(self.observation_space, self.sensor_dim)
        self.mlp_extractor = _AsymmetricMlpExtractor(
            self.sensor_dim, self.vf_features_extractor.features_dim, self.net_arch, self.activation_fn, self.device
        )

    def _get_constructor_parameters(self) -> dict:
        return {**super()._get_constructor_parameters(), "sensor_dim": self.sensor_dim}


class PrivilegedSACPolicy(SACPolicy):
    """SAC's ``MlpPolicy`` with privileged critics: the actor's features are the first
    ``sensor_dim`` entries of the observation (:class:`SensorFeatures`); the twin critics (and
    their targets) see the whole observation."""

    def __init__(self, *args, sensor_dim: int, **kwargs) -> None:
        self.sensor_dim = int(sensor_dim)
        kwargs["share_features_extractor"] = False
        super().__init__(*args, **kwargs)

    def make_actor(self, features_extractor=None) -> Actor:
        features = SensorFeatures(self.observation_space, self.sensor_dim)
        actor_kwargs = self._update_features_extractor(self.actor_kwargs, features)
        return Actor(**actor_kwargs).to(self.device)

    def _get_constructor_parameters(self) -> dict:
        return {**super()._get_constructor_parameters(), "sensor_dim": self.sensor_dim}


#: The privileged-critic policy class of each algorithm of :data:`agents.config.PRIVILEGED_CRITIC`.
PRIVILEGED_ALGORITHMS = dict(zip(PRIVILEGED_CRITIC, (PrivilegedActorCriticPolicy, PrivilegedSACPolicy), strict=True))


def privileged_policy(algo: str):
    """The privileged-critic policy class of ``algo`` (a ``ValueError`` naming the ones there are)."""
    if algo not in PRIVILEGED_ALGORITHMS:
        raise ValueError(f"privileged_critic needs algo one of {sorted(PRIVILEGED_ALGORITHMS)}, got {algo!r}")
    return PRIVILEGED_ALGORITHMS[algo]


def privileged_layer(venv: VecEnv) -> PrivilegedStateVecEnv | None:
    """The :class:`PrivilegedStateVecEnv` in ``venv``'s stack, or ``None``."""
    while isinstance(venv, VecEnvWrapper):
        if isinstance(venv, PrivilegedStateVecEnv):
            return venv
        venv = venv.venv
    return None
