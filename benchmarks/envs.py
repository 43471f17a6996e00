"""Env throughput: the single env, the native vector env and SB3 adapter, against
Gymnasium's ``SyncVectorEnv`` and SB3's ``DummyVecEnv`` of the single env.

    python benchmarks/envs.py                # steps per second, side by side
    python benchmarks/envs.py --scores       # also the reference laws' scores on both tasks

Every figure is the best of ``--repeats`` timed runs of ``--steps`` vector steps (the single
env: ten times as many runs; 64 envs: an eighth of the steps, at least 5; after a warm-up that
compiles the kernel), so that another process on the machine costs a repeat, not the figure: many
short runs, of which on a shared machine some go undisturbed; the runs of the rows of one table
take turns, so that their ratios compare like with like. Actions are zero (the cost of a step does not depend
on them). The rate is env steps per second: vector steps times ``num_envs``. "numba kernel
alone" is the simulator's compiled loop called directly on its arrays, "simulator alone"
``RiserSimulator.advance`` over one control period with no env around it: the physics floor
that no env on the same machine can beat. Each row's rate is also given as a share of its
table's floor (the single env's: of ``RiserSimulator.advance``), beside the share the native
vector env and the SB3 adapter aim at (:data:`TARGETS`).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import gymnasium as gym
import numpy as np

import riser_gym  # noqa: F401  (registers the ids)
from riser_gym.envs import RiserVesselVectorEnv
from riser_gym.simulator import RiserSimulator

ENV_ID = "RiserVessel3D-v1"
#: A time limit never reached while timing (no resets inside the timed loops).
NO_LIMIT = 10**9
#: The vector envs' floor: the batched simulator alone (the first row of each vector table).
FLOOR = "simulator alone (the floor)"
#: The SB3 adapter as training builds it (:func:`agents.engine.make_training_env`): per-env infos of
#: :data:`agents.engine.TRAINING_INFO_KEYS`. The default adapter's row (every entry, as DummyVecEnv's) is beside it.
SB3_TRAINING = "SB3 adapter, training's info_keys"
#: The share of the floor each front end aims at, by batch size: the batched step should cost
#: little more than its physics (issue 35).
TARGETS = {64: {"native vector env": 0.90, SB3_TRAINING: 0.80}}


def _best_rates(steps_by_name: dict, num_envs: int, steps: int, repeats: int) -> dict[str, float]:
    """Env steps per second of each ``step()`` (one call steps ``num_envs`` envs), best of
    ``repeats`` runs of ``steps`` calls; the runs take turns, so that load that comes and goes
    during the run costs each of them alike and their ratios stay fair. Each run follows two
    untimed calls, so that it starts as warm as it goes on (numba's threads awake, its arrays in
    cache), whichever row ran before it."""
    for step in steps_by_name.values():
        for _ in range(10):
            step()
    best = dict.fromkeys(steps_by_name, np.inf)
    for _ in range(repeats):
        for name, step in steps_by_name.items():
            step()
            step()
            start = time.perf_counter()
            for _ in range(steps):
                step()
            best[name] = min(best[name], time.perf_counter() - start)
    return {name: num_envs * steps / seconds for name, seconds in best.items()}


def single_env_rates(steps: int, repeats: int) -> dict[str, float]:
    """One riser, one control period per call: the numba kernel called directly on the simulator's
    arrays (the physics with nothing around it), ``RiserSimulator.advance``, the env and the
    env as ``gym.make`` wraps it."""
    from riser_gym import _kernel

    sim = RiserSimulator()
    force = np.zeros((1, 3))
    n_steps = sim.steps_for(0.1)
    state = (sim._x, sim._v, sim._force, sim._wake, sim._steps, sim._finite, sim._rows, sim._profile, sim._wake_coef)
    raw = riser_gym.envs.RiserVesselEnv()
    raw.reset(seed=0)
    wrapped = gym.make(ENV_ID, max_episode_steps=NO_LIMIT)
    wrapped.reset(seed=0)
    action = np.zeros(3, dtype=np.float32)
    return _best_rates(
        {
            "numba kernel alone": lambda: _kernel.advance_serial(*state, force, n_steps, sim.dt, sim.h, False),
            "RiserSimulator.advance": lambda: sim.advance(force, 0.1),
            "RiserVesselEnv.step (raw)": lambda: raw.step(action),
            "gym.make(id).step (wrapped)": lambda: wrapped.step(action),
        },
        1,
        steps,
        repeats,
    )


def vector_rates(num_envs: int, steps: int, repeats: int) -> dict[str, float]:
    from stable_baselines3.common.vec_env import DummyVecEnv

    from agents.engine import TRAINING_INFO_KEYS
    from riser_gym.envs.sb3 import RiserVesselSB3VecEnv

    actions = np.zeros((num_envs, 3), dtype=np.float32)
    native = RiserVesselVectorEnv(num_envs=num_envs, max_episode_steps=None)
    sb3 = RiserVesselSB3VecEnv(num_envs=num_envs, max_episode_steps=None)
    sb3_training = RiserVesselSB3VecEnv(num_envs=num_envs, max_episode_steps=None, info_keys=TRAINING_INFO_KEYS)
    sync = gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="sync", max_episode_steps=NO_LIMIT)
    dummy = DummyVecEnv([lambda: gym.make(ENV_ID, max_episode_steps=NO_LIMIT) for _ in range(num_envs)])
    native.reset(seed=0)
    sync.reset(seed=0)
    sb3.reset()
    sb3_training.reset()
    dummy.reset()
    sim = RiserSimulator(num_envs=num_envs)
    forces = np.zeros((num_envs, 3))
    return _best_rates(
        {
            FLOOR: lambda: sim.advance(forces, 0.1),
            "native vector env": lambda: native.step(actions),
            "SB3 adapter (RiserVesselSB3VecEnv)": lambda: sb3.step(actions),
            SB3_TRAINING: lambda: sb3_training.step(actions),
            "SyncVectorEnv of the single env": lambda: sync.step(actions),
            "DummyVecEnv of the single env": lambda: dummy.step(actions),
        },
        num_envs,
        steps,
        repeats,
    )


def reference_scores(env_id: str, episodes: int) -> None:
    """Episode cost and its parts of zero, the paper's adaptive law, the sgn law and the tuned
    PD on ``episodes`` episodes of ``env_id`` (env ``i`` seeded ``i``), in one batch."""
    from baselines.adaptive import AdaptiveRobustController, SgnAdaptiveController
    from baselines.classical import PDController, ZeroController

    env = gym.make_vec(env_id, num_envs=episodes)
    print(f"\n{env_id}: mean over {episodes} episode(s) of 100 s, seeds 0..{episodes - 1}; cost = -return")
    header = ("policy", "total", "displacement", "effort", "rate", "max |a| (u, v, w)")
    print("{:>10} {:>9} {:>13} {:>8} {:>8} {:>22}".format(*header))
    for name, policy_class in [
        ("zero", ZeroController),
        ("adaptive", AdaptiveRobustController),
        ("sgn", SgnAdaptiveController),
        ("PD", PDController),
    ]:
        policy = policy_class.from_env(env)
        obs, _ = env.reset(seed=0)
        parts = {key: np.zeros(episodes) for key in ("displacement_cost", "effort_cost", "rate_cost")}
        peak = np.zeros(3)
        start = np.ones(episodes, dtype=bool)
        for _ in range(env.config.max_episode_steps):  # exactly one episode per env
            action, _ = policy.predict(obs, episode_start=start)
            start[:] = False
            peak = np.maximum(peak, np.abs(action).max(axis=0))
            obs, _, terminated, _, info = env.step(action)
            for key in parts:
                parts[key] += info[key]
            if terminated.any():
                raise RuntimeError(f"{name} ended an episode early: termination code {info['termination_code']}")
        means = {key: value.mean() for key, value in parts.items()}
        peak_text = ", ".join(f"{p:.3f}" for p in peak)
        print(
            f"{name:>10} {sum(means.values()):9.2f} {means['displacement_cost']:13.2f} "
            f"{means['effort_cost']:8.2f} {means['rate_cost']:8.2f} {peak_text:>22}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=20, help="vector steps per timed run")
    parser.add_argument("--repeats", type=int, default=100, help="timed runs; the best is reported")
    parser.add_argument("--scores", action="store_true", help="also score the reference laws")
    args = parser.parse_args()

    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, numpy {np.__version__}")
    single = single_env_rates(args.steps, 10 * args.repeats)
    kernel, floor = single["numba kernel alone"], single["RiserSimulator.advance"]
    print(
        "\nSingle env (nominal task, control period 0.1 s = 10 simulator steps; time relative to the kernel's;"
        " rate as a share of RiserSimulator.advance's)"
    )
    for name, rate in single.items():
        share = rate / floor
        print(f"  {name:32s} {rate:10.0f} steps/s  {1e6 / rate:7.1f} us/step   x{kernel / rate:5.2f}  {share:6.1%}")

    for num_envs in (8, 64):
        steps = max(5, args.steps * 8 // num_envs)
        rates = vector_rates(num_envs, steps, args.repeats)
        sync, floor = rates["SyncVectorEnv of the single env"], rates[FLOOR]
        targets = TARGETS.get(num_envs, {})
        print(f"\n{num_envs} envs (env steps per second; share of the floor; ratio to SyncVectorEnv)")
        for name, rate in rates.items():
            target = f"  (target {targets[name]:.0%})" if name in targets else ""
            print(f"  {name:36s} {rate:10.0f}  {rate / floor:6.1%}   x{rate / sync:6.1f}{target}")

    if args.scores:
        reference_scores("RiserVessel3D-v1", 1)
        reference_scores("RiserVessel3DRandom-v1", 16)


if __name__ == "__main__":
    main()
