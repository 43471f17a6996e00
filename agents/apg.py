"""A policy trained by backpropagating the episode cost through the exact model (analytic policy
gradients, truncated backpropagation through time) on the torch backend.

The policy is an MLP on the env's observation (12 signals; 18 with the sensor faults' validity
mask) with a tanh output (the action in ``[-1, 1]^3``). :class:`TorchTask` computes, in torch and
from the simulator's state, what the env computes each control period, with the task's own
arithmetic (:mod:`riser_gym.envs.costs`):
the observation (top displacement and slope, their backward differences over the period,
scaled) and the cost parts (``w_x`` times the trapezoidal mean-square displacement,
``w_u |a|^2``, ``w_du |a - a_prev|^2``); a test checks both against the env. Sensor
noise is added as the env adds it (Gaussian, per task). The task suite's models run here too:
the thrusters' delay, saturation, rate limit and lag (differentiable where not clipped), the wake
oscillators' state, the heaved tension (in the simulator's rows), and the sensor faults, drawn
from the env's own generators (exogenous: a held sample passes no gradient). The crash rules (limit cost, the rest of
the horizon charged) are not modelled: training starts from the task's own initial states and
episodes that cross the displacement limit are scored by the env at evaluation.

Training (:func:`train`): a batch of episodes drawn from the task with training seeds; each
episode is cut into windows of ``window`` control periods; the loss of a window is its mean
cost per env, the state is detached between windows (truncated BPTT), Adam with gradient
clipping. ``python -m agents.apg --env RiserVessel3D-v1 --out runs/apg`` writes ``apg.pt``,
``apg.json`` and ``curve.json`` (training cost per window); ``evaluate.py --policies runs/apg``
scores it like every policy (SB3's ``predict`` protocol). It checkpoints after every batch
(``runs/apg/checkpoints/``): the same command continues a killed run from its last batch.
"""

from __future__ import annotations

import argparse
import copy
import json
import time
from collections import deque
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

import riser_gym  # noqa: F401  (registers the ids)
from agents import rundir
from riser_gym import torch_backend
from riser_gym.envs import costs
from riser_gym.envs.actuator import Actuator, limit_and_lag
from riser_gym.envs.costs import TaskArithmetic
from riser_gym.envs.sensor_faults import SensorFaultState
from riser_gym.envs.task import OBSERVATION_BOUND
from riser_gym.measurements import OBSERVATION_SIZE
from riser_gym.protocol import check_training_split

__all__ = ["APGPolicy", "TorchActuator", "TorchTask", "make_mlp", "train"]


def make_mlp(hidden: tuple[int, ...] = (64, 64), inputs: int = OBSERVATION_SIZE) -> torch.nn.Sequential:
    """The policy: ``inputs`` (the env's observation size) -> ``hidden`` tanh layers -> 3, tanh."""
    layers: list[torch.nn.Module] = []
    size = inputs
    for width in hidden:
        layers += [torch.nn.Linear(size, width), torch.nn.Tanh()]
        size = width
    head = torch.nn.Linear(size, 3)
    torch.nn.init.zeros_(head.weight)  # the untrained policy is zero control, which never crashes
    torch.nn.init.zeros_(head.bias)
    return torch.nn.Sequential(*layers, head, torch.nn.Tanh()).double()


class TorchActuator:
    """The env's thrusters (:class:`riser_gym.envs.actuator.Actuator`) on tensors, differentiable
    in the command: the same delay line and the same :func:`~riser_gym.envs.actuator.limit_and_lag`
    arithmetic, idle at the start (the env's reset)."""

    def __init__(self, model, num_envs: int, force_limits: np.ndarray, control_dt: float) -> None:
        twin = Actuator(model, 0, force_limits, control_dt)  # its constants, checked as the env's
        self.saturation = torch.as_tensor(twin.saturation)
        self.max_step = None if twin.max_step is None else torch.as_tensor(twin.max_step)
        self.lag_gain = twin.lag_gain
        zero = torch.zeros((num_envs, 3), dtype=torch.float64)
        self.delay_line = deque(zero for _ in range(twin.delay_periods))
        self.set_point, self.force = zero, zero

    def apply(self, command: torch.Tensor) -> torch.Tensor:
        """The applied force ``(n, 3)`` [N] of this period for the commanded one."""
        delayed = command
        if self.delay_line:
            delayed = self.delay_line.popleft()
            self.delay_line.append(command)
        self.set_point, self.force = limit_and_lag(
            delayed, self.set_point, self.force, self.saturation, self.max_step, self.lag_gain, torch.clamp
        )
        return self.force

    def detach(self) -> None:
        """Cut the graph here (truncated backpropagation: the next window starts from values)."""
        self.delay_line = deque(c.detach() for c in self.delay_line)
        self.set_point, self.force = self.set_point.detach(), self.force.detach()


class TorchTask:
    """The env's sensors, thrusters and cost, in torch, for the batch of a vector env's
    simulator: the arithmetic of :mod:`riser_gym.envs.costs` on tensors, the actuator model
    where the task has one (:class:`TorchActuator`), and the wake oscillators' state carried
    through :func:`riser_gym.torch_backend.advance` where the task has VIV (the heave model
    lives in the simulator's rows). Sensor faults are not modelled: a task with them is refused."""

    def __init__(self, vec) -> None:
        task = vec.unwrapped.task
        config = task.config
        if config.observation_window != 1:
            window = config.observation_window
            raise ValueError(f"the torch task observes the last period: observation_window must be 1, got {window}")
        arithmetic = TaskArithmetic.of(config)
        self.sim = task.sim
        self.inverse_scales = torch.as_tensor(arithmetic.inverse_scales)
        self.node_weights = torch.as_tensor(arithmetic.node_weights)
        # What the displacement cost is measured from, as the env's kernel reads it: the chord's
        # share of the top and each episode's mean shape (both zero on a task charging from rest;
        # set at the episodes' reset, which a torch task is made after).
        self.chord = torch.as_tensor(task._chord)
        self.reference = torch.as_tensor(task.mean_shape())
        self.about_mean = config.displacement_reference != "rest"
        self.weights = [float(w) for w in arithmetic.cost_weights]
        self.force_limits = torch.as_tensor(task.force_limits)
        self.noise_std = torch.as_tensor(arithmetic.noise_std)
        self.control_dt = arithmetic.control_dt
        self.substeps = self.sim.steps_for(config.control_dt)
        self.actuator = None
        if config.actuator is not None:
            self.actuator = TorchActuator(config.actuator, task.num_envs, task.force_limits, config.control_dt)
        self.wake = config.viv is not None
        self.faults = None  # the sensor faults: exogenous, drawn in numpy as the env draws them
        if config.sensor_faults is not None:
            self.faults = SensorFaultState(config.sensor_faults, task.num_envs, config.control_dt)
            # the env's generators after its reset: the same noise and faults as the env would draw
            self.rngs = copy.deepcopy(vec.unwrapped._generators)
            self.noisy = bool(config.displacement_noise or config.slope_noise)
        self.observation_size = task.observation_size

    def applied_force(self, action: torch.Tensor) -> torch.Tensor:
        """The force ``(n, 3)`` [N] on the vessel for the action in ``[-1, 1]^3``: through the
        thrusters where the task has them."""
        force = action * self.force_limits
        return force if self.actuator is None else self.actuator.apply(force)

    def advance(self, state: dict, force: torch.Tensor) -> dict:
        """One control period of the simulator from ``state`` (``x, v, force, steps`` and, with
        VIV, ``wake``) under the applied ``force``; the new state (the other entries kept)."""
        args = (state["x"], state["v"], state["force"], state["steps"], state["rows"], state["profile"], force)
        args += (self.substeps, state["dt"], state["h"])
        if not self.wake:
            x, v, f, steps = torch_backend.advance(*args)
            return {**state, "x": x, "v": v, "force": f, "steps": steps}
        x, v, f, steps, wake = torch_backend.advance(*args, wake=state["wake"], wake_coef=state["wake_coef"])
        return {**state, "x": x, "v": v, "force": f, "steps": steps, "wake": wake}

    def detach(self, state: dict) -> dict:
        """``state`` and the thrusters' state cut from the graph (the next window starts here)."""
        if self.actuator is not None:
            self.actuator.detach()
        return {key: value.detach() if torch.is_tensor(value) else value for key, value in state.items()}

    def sample(
        self, x: torch.Tensor, generator: torch.Generator | None, previous: torch.Tensor | None = None
    ) -> torch.Tensor:
        """Top displacement and slope ``(n, 6)``, with the sensors' noise. With sensor faults (a
        period after the reset, ``previous`` the last sample): the env's draws (noise, then one
        period of :class:`~riser_gym.envs.sensor_faults.SensorFaultState`) from the env's own
        generators, a dropped sensor holding ``previous``; ``generator`` is then not used."""
        sample = torch.cat([x[:, :, -1], costs.top_slope(x, self.sim.h)], dim=1)
        if self.faults is not None and previous is not None:
            n = sample.shape[0]
            noise = np.zeros((n, 6))
            if self.noisy:
                noise = np.stack([self.noise_std.numpy() * rng.standard_normal(6) for rng in self.rngs])
            error = torch.as_tensor(self.faults.advance(range(n), self.rngs, noise))
            return torch.where(torch.as_tensor(self.faults.valid), sample + error, previous)
        if generator is not None and bool((self.noise_std > 0).any()):
            sample = sample + torch.randn(sample.shape, generator=generator, dtype=sample.dtype) * self.noise_std
        return sample

    def observe(self, sample: torch.Tensor, previous: torch.Tensor) -> torch.Tensor:
        """The env's observation: the scaled samples and rates, and with sensor faults the validity mask."""
        rates = costs.sample_rates(sample, previous, self.control_dt)
        scaled = (torch.cat([sample, rates], dim=1) * self.inverse_scales).clamp(-OBSERVATION_BOUND, OBSERVATION_BOUND)
        if self.faults is None:
            return scaled
        return torch.cat([scaled, torch.as_tensor(self.faults.valid, dtype=scaled.dtype)], dim=1)

    def cost(
        self, x: torch.Tensor, action: torch.Tensor, previous_action: torch.Tensor | None, rate_penalty: float = 1.0
    ) -> torch.Tensor:
        """The task's cost of one control period; ``rate_penalty`` multiplies its rate weight
        ``w_du`` (1: the task's own cost)."""
        charged = costs.vibration(x, self.chord, self.reference) if self.about_mean else x
        cost = self.weights[0] * costs.mean_square(charged, self.node_weights)
        cost = cost + costs.effort_cost(action, self.weights[1])
        if previous_action is not None:
            cost = cost + rate_penalty * self.rate_cost(action, previous_action)
        return cost

    def rate_cost(self, action: torch.Tensor, previous_action: torch.Tensor) -> torch.Tensor:
        """``w_du |a - a_prev|^2`` per env."""
        return costs.rate_cost(action, previous_action, self.weights[2])


def _episodes(env_id: str, n: int, seed: int, env_kwargs: dict):
    vec = gym.make_vec(env_id, num_envs=n, **env_kwargs)
    vec.reset(seed=seed)
    return vec, TorchTask(vec), torch_backend.state_of(vec.unwrapped.task.sim)


def _base_action(base, observation: torch.Tensor, episode_start: bool) -> torch.Tensor:
    """The base law's action on the (detached) observation: a constant of the gradient, so that
    the policy learns the correction on top of it (the law's own dependence on the state is not
    differentiated)."""
    start = np.full(observation.shape[0], episode_start)
    action, _ = base.predict(observation.detach().numpy().astype(np.float32), episode_start=start)
    return torch.as_tensor(np.asarray(action, dtype=np.float64))


def pd_action(law, observation: torch.Tensor) -> torch.Tensor:
    """The PD law's action (:class:`baselines.classical.PDController`) in torch, differentiable
    in the observation: ``clip((-kp d - kd d_dot) / limits, -1, 1)``."""
    scales, limits = law.scales, torch.as_tensor(law.limits.vector())
    displacement = observation[:, 0:3] * scales.displacement
    velocity = observation[:, 6:9] * scales.velocity
    force = -torch.as_tensor(law.kp) * displacement - torch.as_tensor(law.kd) * velocity
    return torch.clamp(force / limits, -1.0, 1.0)


#: Base laws with a differentiable torch form: the gradient then runs through the law's own
#: response to the state (a strong feedback law held constant would cancel what the residual
#: does). The others enter the gradient as constants.
TORCH_LAWS = {"pd": pd_action}


def train(
    env_id: str = "RiserVessel3D-v1",
    iterations: int = 200,
    batch: int = 16,
    window: int = 50,
    hidden: tuple[int, ...] = (64, 64),
    lr: float = 1e-3,
    seed: int = 0,
    env_kwargs: dict | None = None,
    log=print,
    residual_alpha: float | None = None,
    base: str = "adaptive",
    rate_penalty: float = 1.0,
    checkpoints: str | Path | None = None,
) -> tuple[torch.nn.Sequential, list[dict]]:
    """Train an MLP policy by truncated BPTT; return it and the curve (cost per window). With
    ``residual_alpha``, the residual form: the action is ``clip(base_law(obs) + alpha *
    mlp(obs), -1, 1)``, ``base`` a name of :data:`baselines.residual.BASE_LAWS` (default the
    paper's adaptive law; its states advance as when it runs alone). A law of
    :data:`TORCH_LAWS` is differentiated through; any other is a constant of the gradient.
    ``rate_penalty`` multiplies the task's rate weight in the training loss only (a smoothness
    regulariser: above 1 it trades cost for less chattering); the curve and every evaluation
    report the task's own cost.

    With ``checkpoints`` (a folder), the training state (policy, Adam, the noise generator, the
    curve, the batch count) is written there after every batch of episodes, the one point where
    nothing is in flight (the next batch starts from fresh episodes), and a run whose folder holds
    a complete checkpoint of the same settings continues from it: a killed run loses at most one
    batch's updates, and resumes to the same parameters, to the bit, as the uninterrupted run
    (tested). ``iterations`` is the budget; a larger one continues a finished run."""
    if not (np.isfinite(rate_penalty) and rate_penalty >= 0.0):
        raise ValueError(f"rate_penalty must be finite and >= 0, got {rate_penalty}")
    check_training_split(env_kwargs or {})
    from baselines.residual import base_law_class

    base_class = base_law_class(base)  # a bad name fails before any work
    torch_law = TORCH_LAWS.get(base)

    def base_action_of(law, observation: torch.Tensor, episode_start: bool) -> torch.Tensor:
        return torch_law(law, observation) if torch_law else _base_action(law, observation, episode_start)

    probe = gym.make(env_id, **(env_kwargs or {}))
    inputs = probe.observation_space.shape[0]  # 12, or 18 with the sensor faults' validity mask
    probe.close()
    if residual_alpha is not None and inputs != OBSERVATION_SIZE:
        raise ValueError(f"the residual form corrects a law on the 12 healthy signals: {env_id} observes {inputs}")
    torch.manual_seed(seed)
    policy = make_mlp(hidden, inputs)
    optimizer = torch.optim.Adam(policy.parameters(), lr=lr)
    generator = torch.Generator().manual_seed(seed)
    curve: list[dict] = []
    episode, done, elapsed = 0, 0, 0.0
    settings = {
        "env": env_id,
        "env_kwargs": env_kwargs or {},
        "batch": batch,
        "window": window,
        "hidden": list(hidden),
        "lr": lr,
        "seed": seed,
        "residual_alpha": residual_alpha,
        "base": base,
        "rate_penalty": rate_penalty,
    }
    if checkpoints is not None:
        resumed = _read_checkpoint(checkpoints, settings)
        if resumed is not None:
            policy.load_state_dict(resumed["policy"])
            optimizer.load_state_dict(resumed["optimizer"])
            generator.set_state(resumed["generator"])
            curve, episode, done = resumed["curve"], resumed["episode"], resumed["done"]
            elapsed = curve[-1]["wall_s"] if curve else 0.0
            log(f"resuming from iteration {done} (batch {episode}; {checkpoints})")
    start = time.perf_counter() - elapsed
    while done < iterations:
        # a fresh batch of training episodes (seeds below 10000; held-out seeds are 20000+)
        vec, task, state = _episodes(env_id, batch, seed * 1000 + episode * batch, env_kwargs or {})
        episode += 1
        previous = task.sample(state["x"], generator)
        observation = task.observe(previous, previous)
        observation[:, 6:OBSERVATION_SIZE] = 0.0  # the first observation has no rates (the riser starts at rest)
        previous_action = None
        law = None
        if residual_alpha is not None:
            law = base_class.from_env(vec)
            base_action = base_action_of(law, observation, True)
        horizon = vec.unwrapped.task.config.max_episode_steps or 1000
        for _ in range(0, horizon, window):
            total = torch.zeros((), dtype=torch.float64)  # the task's cost (the curve)
            rates = torch.zeros((), dtype=torch.float64)  # its rate part
            for _ in range(window):
                action = policy(observation)
                if law is not None:
                    action = torch.clamp(base_action + residual_alpha * action, -1.0, 1.0)
                state = task.advance(state, task.applied_force(action))
                total = total + task.cost(state["x"], action, previous_action).mean()
                if rate_penalty != 1.0 and previous_action is not None:
                    rates = rates + task.rate_cost(action, previous_action).mean()
                sample = task.sample(state["x"], generator, previous)
                observation, previous, previous_action = task.observe(sample, previous), sample, action
                if law is not None:
                    base_action = base_action_of(law, observation, False)
            optimizer.zero_grad()
            # the loss charges the rate part rate_penalty times
            ((total + (rate_penalty - 1.0) * rates) / window).backward()
            torch.nn.utils.clip_grad_norm_(policy.parameters(), 1.0)
            optimizer.step()
            curve.append(
                {
                    "iteration": done,
                    "window_cost_per_step": float(total.detach()) / window,
                    "wall_s": time.perf_counter() - start,
                }
            )
            done += 1
            if done % 20 == 0:
                cost, wall = float(total.detach()) / window, time.perf_counter() - start
                log(f"iteration {done}: cost per step {cost:.4g} ({wall:.0f} s)")
            state = task.detach(state)
            observation, previous = observation.detach(), previous.detach()
            previous_action = previous_action.detach()
            if law is not None and torch_law:  # the next window's graph starts at the detached state
                base_action = torch_law(law, observation)
            if done >= iterations:
                break
        vec.close()
        if checkpoints is not None and done % max(1, -(-horizon // window)) == 0:  # a whole batch: resumable
            _write_checkpoint(checkpoints, settings, policy, optimizer, generator, curve, episode, done)
    return policy, curve


#: A checkpoint's parts: the training state of :func:`train` (``torch.save``), and its settings.
CHECKPOINT_STATE, CHECKPOINT_SETTINGS = "apg_state.pt", "settings.json"


def _write_checkpoint(folder, settings, policy, optimizer, generator, curve, episode, done) -> None:
    from agents.checkpoints import write_checkpoint

    state = {
        "policy": policy.state_dict(),
        "optimizer": optimizer.state_dict(),
        "generator": generator.get_state(),
        "curve": curve,
        "episode": episode,
        "done": done,
    }
    parts = {
        CHECKPOINT_STATE: lambda path: torch.save(state, path),
        CHECKPOINT_SETTINGS: lambda path: path.write_text(json.dumps(settings, indent=1, sort_keys=True)),
    }
    write_checkpoint(folder, done, parts)


def _read_checkpoint(folder, settings: dict) -> dict | None:
    """The newest complete checkpoint's training state in ``folder`` (``None``: none), after
    checking that it was written with ``settings``; a one-line ``ValueError`` otherwise."""
    from agents.checkpoints import newest_complete

    checkpoint, _ = newest_complete(folder, (CHECKPOINT_STATE, CHECKPOINT_SETTINGS))
    if checkpoint is None:
        return None
    written = json.loads(checkpoint.part(CHECKPOINT_SETTINGS).read_text())
    expected = json.loads(json.dumps(settings, sort_keys=True))  # as JSON holds them (tuples are lists)
    differ = sorted(k for k in {*written, *expected} if written.get(k) != expected.get(k))
    if differ:
        raise ValueError(
            f"{checkpoint.path} was written with other settings ({', '.join(f'{k}={written.get(k)!r}' for k in differ)}"
            f"; this run has {', '.join(f'{k}={expected.get(k)!r}' for k in differ)}): give another --out"
        )
    return torch.load(checkpoint.part(CHECKPOINT_STATE), weights_only=True)


class APGPolicy:
    """A trained MLP in SB3's ``predict`` protocol (deterministic)."""

    def __init__(self, policy: torch.nn.Sequential, base=None, alpha: float | None = None) -> None:
        self.policy = policy.eval()
        self.base, self.alpha = base, alpha

    @classmethod
    def load(cls, run_dir: str | Path, env=None) -> APGPolicy:
        """The policy of ``run_dir``; a residual one needs ``env`` (its base law's ``from_env``)."""
        config = json.loads((Path(run_dir) / "apg.json").read_text())
        policy = make_mlp(tuple(config["hidden"]), config.get("observation_size", OBSERVATION_SIZE))
        policy.load_state_dict(torch.load(Path(run_dir) / "apg.pt", weights_only=True))
        alpha = config.get("residual_alpha")
        if alpha is None:
            return cls(policy)
        from baselines.residual import base_law

        if env is None:
            raise ValueError(f"{run_dir} is a residual policy: load it with the env its base law runs on")
        return cls(policy, base_law(config.get("base", "adaptive"), env), alpha)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=np.float64)
        single = obs.ndim == 1
        with torch.no_grad():
            action = self.policy(torch.as_tensor(obs.reshape(-1, self.policy[0].in_features))).numpy()
        if self.base is not None:
            base, _ = self.base.predict(
                obs.reshape(-1, OBSERVATION_SIZE).astype(np.float32), episode_start=episode_start
            )
            action = np.clip(np.asarray(base, dtype=np.float64) + self.alpha * action, -1.0, 1.0)
        action = action.astype(np.float32)
        return (action[0] if single else action), state


def main(argv: list[str] | None = None) -> None:
    from baselines.residual import BASE_LAWS

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="RiserVessel3D-v1")
    parser.add_argument("--iterations", type=int, default=200, help="updates (windows) (default: 200)")
    parser.add_argument("--batch", type=int, default=16, help="episodes per batch (default: 16)")
    parser.add_argument("--window", type=int, default=50, help="control periods per window (default: 50)")
    parser.add_argument("--lr", type=float, default=1e-3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--residual-alpha",
        type=float,
        default=None,
        help="train the residual form on the base law (--base), with this alpha in (0, 1]",
    )
    parser.add_argument(
        "--base",
        default="adaptive",
        choices=sorted(BASE_LAWS),
        help="the law a residual policy corrects (default: adaptive, the paper's law)",
    )
    parser.add_argument(
        "--rate-penalty",
        type=float,
        default=1.0,
        help="multiplies the task's rate weight w_du in the training loss only, >= 0 (default: 1, the "
        "task's cost); above 1 the policy chatters less at some cost",
    )
    parser.add_argument(
        "--env-kwargs", default="{}", help="JSON dict of env keyword arguments (the training split's; recorded)"
    )
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    from agents.cli import parse_env_kwargs

    try:
        env_kwargs = parse_env_kwargs(args.env_kwargs)
    except ValueError as error:
        parser.exit(2, f"agents.apg: error: {error}\n")
    for name in ("iterations", "batch", "window"):
        if getattr(args, name) < 1:
            parser.error(f"--{name} must be >= 1, got {getattr(args, name)}")
    hidden = (64, 64)
    if args.residual_alpha is not None and not 0.0 < args.residual_alpha <= 1.0:
        parser.error(f"--residual-alpha must be in (0, 1], got {args.residual_alpha}")
    if not (np.isfinite(args.rate_penalty) and args.rate_penalty >= 0.0):
        parser.error(f"--rate-penalty must be finite and >= 0, got {args.rate_penalty}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        policy, curve = train(
            args.env,
            args.iterations,
            args.batch,
            args.window,
            hidden,
            args.lr,
            args.seed,
            residual_alpha=args.residual_alpha,
            base=args.base,
            rate_penalty=args.rate_penalty,
            env_kwargs=env_kwargs,
            checkpoints=out / rundir.CHECKPOINTS,  # the folder train.py's runs keep theirs in
        )
    except ValueError as error:  # a checkpoint of other settings, the test split, a bad base
        parser.exit(2, f"agents.apg: error: {error}\n")
    torch.save(policy.state_dict(), out / "apg.pt")
    config = {
        "env": args.env,
        "hidden": list(hidden),
        "observation_size": policy[0].in_features,
        **{
            k: getattr(args, k)
            for k in ("iterations", "batch", "window", "lr", "seed", "residual_alpha", "rate_penalty")
        },
    }
    if args.residual_alpha is not None:
        config["base"] = args.base
    if env_kwargs:
        config["env_kwargs"] = env_kwargs
    (out / "apg.json").write_text(json.dumps(config, indent=1))
    (out / "curve.json").write_text(json.dumps(curve, indent=1))
    print(f"wrote {out}/apg.pt, apg.json, curve.json")


if __name__ == "__main__":
    main()
