"""End-to-end training throughput: env steps per second, and the share spent in the env.

    python benchmarks/training.py [--steps 65536] [--n-envs 8 64] [--algos ppo sac] [--recipe]

For each algorithm and batch size, trains an SB3 model (SB3's own hyperparameters, as
``train.py --no-recipe``; with ``--recipe``, each algorithm's from-scratch recipe of
``agents/hyperparams/<algo>.yml`` instead, its own n_envs, normalisation and wrappers, so that
an agent step of ``action_repeat = k`` counts ``k`` env steps) on ``RiserVessel3D-v1`` for
``--steps`` env steps (after a short warm-up
that compiles the kernels), with the VecEnv wrapped in a timer, and prints the end-to-end env
steps/s, the time in the env's ``step``/``reset`` against the rest (the policy's forward
passes while collecting, and the gradient updates), and, side by side, the env alone under
random actions at the same batch size (the ceiling a learner could reach). Figures, not
assertions: the machine is shared and noisy.

With several ``--algos``, the last column is each one's env steps/s over the first's, and the
measurements take turns (each repeat runs every algorithm once), so that a machine's load
weighs on all alike: SBX's algorithms (JAX, the ``[jax]`` extra) beside SB3's SAC at the same
envs, decisions, networks and updates (their recipes; CrossQ's critics are its recipe's):

    python benchmarks/training.py --recipe --algos sac sbx_sac sbx_tqc sbx_crossq --steps 32768

``--baseline`` also trains each with the libraries' default learner settings (torch's and numba's
default threads, Adam's per-tensor loop) in place of :func:`agents.factory.make_model`'s
(:func:`agents.threads.single_threaded_learner`, Adam's ``foreach``), which compute the same
numbers, and prints the speed-up; ``--repeats`` keeps the best of several runs of each, the runs
taking turns.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import torch
from stable_baselines3.common.vec_env import VecEnvWrapper

from agents.config import ALGORITHMS, OFF_POLICY
from agents.factory import make_model, make_vec_env

ENV = "RiserVessel3D-v1"
#: Torch's intra-op threads before anything here changes them (its default: one per core).
DEFAULT_TORCH_THREADS = torch.get_num_threads()


class TimedVecEnv(VecEnvWrapper):
    """Accumulates the wall-clock time spent inside the wrapped VecEnv."""

    def __init__(self, venv) -> None:
        super().__init__(venv)
        self.seconds = 0.0

    def reset(self):
        start = time.perf_counter()
        obs = self.venv.reset()
        self.seconds += time.perf_counter() - start
        return obs

    def step_wait(self):
        start = time.perf_counter()
        out = self.venv.step_wait()
        self.seconds += time.perf_counter() - start
        return out


def env_alone(n_envs: int, steps: int) -> float:
    """Env steps/s of the SB3 adapter under random actions."""
    venv = make_vec_env(ENV, n_envs)
    venv.reset()
    rng = np.random.default_rng(0)
    actions = rng.uniform(-0.1, 0.1, (max(1, steps // n_envs), n_envs, 3)).astype(np.float32)
    venv.step(actions[0])  # compile
    start = time.perf_counter()
    for a in actions:
        venv.step(a)
    return len(actions) * n_envs / (time.perf_counter() - start)


def library_defaults(model) -> None:
    """Undo :func:`agents.factory.make_model`'s learner settings on ``model``: torch's and numba's
    default thread counts, and Adam's per-tensor loop (``foreach=None``: torch's choice on CPU)."""
    import numba

    torch.set_num_threads(DEFAULT_TORCH_THREADS or os.cpu_count())
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    owners = (model.policy, getattr(model, "actor", None), getattr(model, "critic", None))
    optimizers = [owner.optimizer for owner in owners if getattr(owner, "optimizer", None) is not None]
    if getattr(model, "ent_coef_optimizer", None) is not None:
        optimizers.append(model.ent_coef_optimizer)
    for optimizer in optimizers:
        for group in optimizer.param_groups:
            group["foreach"] = None


def training(algo: str, n_envs: int, steps: int, recipe: dict | None = None, baseline: bool = False) -> dict:
    """Train for about ``steps`` env steps; with ``recipe`` (:func:`agents.recipes.load_recipe`)
    its n_envs, env stack, hyperparameters and zero-initialised head; with ``baseline``, under
    :func:`library_defaults`."""
    repeat, zero_init = 1, False
    if recipe is None:
        venv = TimedVecEnv(make_vec_env(ENV, n_envs))
        hp = {}  # SB3's defaults
    else:
        hp = dict(recipe["hyperparameters"])
        repeat, zero_init = recipe.get("action_repeat", 1), recipe.get("zero_init", True)
        stack = {
            "normalize": recipe["normalize"],
            "normalize_reward": recipe["normalize_reward"],
            "history": recipe["history"],
            "previous_action": recipe.get("previous_action", False),
            "action_ramp": recipe.get("action_ramp", False),
            "action_scale": recipe.get("action_scale", 1.0),
        }
        venv = TimedVecEnv(make_vec_env(ENV, n_envs, action_repeat=repeat, gamma=hp["gamma"], **stack))
    on_policy = algo not in OFF_POLICY
    if not on_policy:
        hp["learning_starts"] = min(hp.get("learning_starts", 0), 1000)
    model = make_model(algo, venv, hp, seed=0, tensorboard_log=None, zero_init=zero_init)
    if baseline:
        library_defaults(model)
    warm_up = n_envs * hp.get("n_steps", 256) if on_policy else 2000
    model.learn(total_timesteps=warm_up)  # compile, allocate
    venv.seconds = 0.0
    done_before = model.num_timesteps
    start = time.perf_counter()
    model.learn(total_timesteps=max(1, steps // repeat), reset_num_timesteps=False)
    wall = time.perf_counter() - start
    # the agent steps SB3 actually took: an on-policy learner always collects whole rollouts
    # (n_envs x n_steps), which can be many more than asked for
    agent_steps = model.num_timesteps - done_before
    return {"steps_per_s": agent_steps * repeat / wall, "env_share": venv.seconds / wall, "wall_s": wall}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=65536, help="env steps per measurement (default: 65536)")
    parser.add_argument("--n-envs", type=int, nargs="+", default=[8, 64], help="batch sizes (default: 8 64)")
    parser.add_argument("--algos", nargs="+", default=["ppo", "sac"], choices=sorted(ALGORITHMS))
    parser.add_argument(
        "--recipe", action="store_true", help="train with each algorithm's from-scratch recipe (its own n_envs)"
    )
    parser.add_argument(
        "--baseline", action="store_true", help="also train with the libraries' default learner settings"
    )
    parser.add_argument("--repeats", type=int, default=1, help="runs of each measurement; the best is reported")
    args = parser.parse_args(argv)
    versus = len(args.algos) > 1
    header = (
        f"{'algo':>10} {'n_envs':>6} {'env steps/s':>12} {'env share':>10} {'env alone [steps/s]':>20} {'ratio':>6}"
    )
    if args.baseline:
        header += f" {'defaults [steps/s]':>19} {'speed-up':>8}"
    if versus:
        header += f" {'vs ' + args.algos[0]:>10}"
    print(header)
    cases = []  # (algo, n_envs, env steps, recipe)
    for algo in args.algos:
        recipe = None
        if args.recipe:
            from agents.recipes import load_recipe

            recipe = load_recipe(algo, ENV, residual=False)
        for n in [recipe["n_envs"]] if recipe else args.n_envs:
            on_policy = algo not in OFF_POLICY
            steps = args.steps if on_policy else max(2000, args.steps // 8)  # off-policy is ~10x slower
            if recipe and not on_policy:
                steps *= recipe.get("action_repeat", 1)  # as many gradient steps as without repeat
            cases.append((algo, n, steps, recipe))
    runs: dict[tuple, list[dict]] = {}
    for _ in range(args.repeats):  # each repeat runs every case once: a load spike weighs on all alike
        for algo, n, steps, recipe in cases:
            for baseline in (True, False) if args.baseline else (False,):
                runs.setdefault((algo, n, baseline), []).append(training(algo, n, steps, recipe, baseline=baseline))
    first = None
    for algo, n, steps, _ in cases:
        result = max(runs[algo, n, False], key=lambda r: r["steps_per_s"])
        first = first or result
        alone = env_alone(n, steps)
        line = (
            f"{algo:>10} {n:>6} {result['steps_per_s']:>12.0f} {100 * result['env_share']:>9.0f}% "
            f"{alone:>20.0f} {result['steps_per_s'] / alone:>6.2f}"
        )
        if args.baseline:
            before = max(r["steps_per_s"] for r in runs[algo, n, True])
            line += f" {before:>19.0f} {result['steps_per_s'] / before:>7.2f}x"
        if versus:
            line += f" {result['steps_per_s'] / first['steps_per_s']:>9.2f}x"
        print(line, flush=True)


if __name__ == "__main__":
    main()
