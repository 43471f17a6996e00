"""How far the simulator's floating-point programs drift apart: the constants that
``tests/limits.py`` derives every cross-backend tolerance from.

    python benchmarks/cross_backend.py [--periods 1 2 5 10 30 50 100 200 300] [--no-baseline]

The numba kernel, the numpy reference and the torch backend are different floating-point
programs of one scheme, and each is a different program again on another CPU: numba compiles
for the host CPU, numpy and torch (and their BLAS) pick SIMD kernels for it at run time. Besides
this machine's three, a subprocess runs the three on the plain x86-64 paths
(:func:`baseline_cpu_environment`: numba for a generic CPU, no AVX-512 and no FMA; torch's
non-vectorised kernels; numpy without its run-time dispatched SIMD loops; their BLAS at SSE4),
the variables the inner run of ``tests/envs/test_cross_backend.py`` sets. That run draws its own
tasks, so where a draw itself rounds otherwise there (its LAPACK), that is in its figures too.
About five minutes on 2 cores.

Each scenario (one per task family the tests compare: the nominal and random plants, the VIV
wake, the heave-driven tension; the actuator and sensor-fault tasks step the base simulator and
act outside it) is reset from its registered task, copied to each backend and driven by the same
random forces, a new one each 0.1 s period as the tests drive theirs. After each of ``--periods``
periods it prints, per field (the displacement, the velocity, the wake's variable, rate and
coupling acceleration), the difference of each other program to this machine's numba kernel
relative to that field's largest magnitude, in units of ``eps``.

The last table fits, per scenario and field, the affine envelope ``floor + per_step * n_steps``
(in ``eps``) that bounds every program's difference at every horizon, the tightest such line on
average over the horizons: ``floor`` what a few steps give (rounding amplified by the cancellation
in the forces: the tension's ``T p'`` terms nearly cancel between neighbouring elements, so the
velocity and the wake's acceleration carry more than the displacement), ``per_step`` the growth
per internal step after it. ``tests/limits.py``'s ``DRIFT`` holds these figures.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile

import gymnasium as gym
import numpy as np

import riser_gym  # noqa: F401  (registers the ids)

EPS = float(np.finfo(np.float64).eps)
#: The task each scenario's simulator is reset from.
SCENARIOS = {
    "nominal": "RiserVessel3D-v1",
    "random": "RiserVessel3DRandom-v1",
    "viv": "RiserVIVHard-v1",
    "heave": "RiserHeaveHard-v1",
}
BACKENDS = ("numba", "numpy", "torch")
#: Envs per batch: as many draws of the task's random plant, currents and initial shape, each
#: measured against its own scale (an upper bound on what any batch of them shows to its own).
NUM_ENVS = 16
FORCE_SCALE = np.array([1e6, 1e6, 2e5])  # [N], the tests' random forces
WAKE_FIELDS = ("wake_variable", "wake_rate", "wake_acceleration")  # the rows of the simulator's wake state


def baseline_cpu_environment() -> dict[str, str]:
    """The variables that make numba, torch and numpy run their plain x86-64 programs, each as far
    down as it goes: numba compiles for a generic CPU (its cache keys on the CPU name, so the two
    builds do not mix), torch takes its non-vectorised kernels and its BLAS (MKL) and oneDNN their
    SSE4 ones, numpy disables every SIMD target it dispatches to (its baseline, x86-64-v2, stays)
    and its OpenBLAS takes its Nehalem (SSE4.2) kernels."""
    from numpy._core._multiarray_umath import __cpu_dispatch__

    return {
        "NUMBA_CPU_NAME": "generic",
        "ATEN_CPU_CAPABILITY": "default",
        "MKL_ENABLE_INSTRUCTIONS": "SSE4_2",
        "ONEDNN_MAX_CPU_ISA": "SSE41",
        "NPY_DISABLE_CPU_FEATURES": " ".join(__cpu_dispatch__),
        "OPENBLAS_CORETYPE": "Nehalem",
    }


def _simulator(env_id: str, backend: str):
    vec = gym.make_vec(env_id, num_envs=NUM_ENVS)
    vec.reset(seed=4)
    sim = copy.deepcopy(vec.unwrapped.task.sim)
    sim.backend = backend
    return sim


def _fields(sim) -> dict[str, np.ndarray]:
    fields = {"displacement": sim.displacement.copy(), "velocity": sim.velocity.copy()}
    if any(w is not None for w in sim.wakes):
        fields.update({name: sim._wake[:, row].copy() for row, name in enumerate(WAKE_FIELDS)})
    return fields


def rollout(env_id: str, backend: str, periods: list[int]) -> dict[int, dict[str, np.ndarray]]:
    """The fields of ``env_id``'s simulator on ``backend`` after each of ``periods`` periods."""
    sim = _simulator(env_id, backend)
    rng = np.random.default_rng(1)
    states, done = {}, 0
    for target in sorted(periods):
        for _ in range(target - done):
            sim.advance(rng.uniform(-1, 1, (NUM_ENVS, 3)) * FORCE_SCALE, 0.1)
        done = target
        states[target] = _fields(sim)
    return states


def relative_difference(actual: np.ndarray, desired: np.ndarray) -> float:
    """The largest over the envs of ``max |actual - desired| / max |desired|``, each env to its
    own scale: at least what ``tests/limits.py`` bounds for any batch of them, whose scale is the
    batch's largest magnitude."""
    axes = tuple(range(1, desired.ndim))
    scale = np.abs(desired).max(axis=axes)
    return float((np.abs(actual - desired).max(axis=axes)[scale > 0] / scale[scale > 0]).max())


def affine_envelope(steps: np.ndarray, difference: np.ndarray) -> list[float]:
    """``[floor, per_step]`` (both >= 0) with ``floor + per_step * n >= difference`` at every
    horizon ``n`` of ``steps``, the tightest on average over the horizons (a linear programme:
    the line lies on the upper hull of the measured points)."""
    from scipy.optimize import linprog

    constraints = -np.stack([np.ones_like(steps, dtype=float), steps.astype(float)], axis=1)
    fit = linprog([len(steps), float(steps.sum())], A_ub=constraints, b_ub=-difference, bounds=[(0, None)] * 2)
    floor, per_step = fit.x
    return [float(f"{floor:.3g}"), float(f"{per_step:.3g}")]


def _baseline_rollouts(periods: list[int]) -> dict:
    """Every backend's rollouts on the baseline CPU, from a subprocess (the variables are read at
    import), with a fresh numba cache so that its compile is its own."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp, **baseline_cpu_environment())
        out = os.path.join(tmp, "baseline.npz")
        subprocess.run([sys.executable, __file__, "--dump", out, "--periods", *map(str, periods)], env=env, check=True)
        with np.load(out) as data:
            result: dict = {}
            for key in data.files:
                backend, name, period, field = key.split("/")
                result.setdefault(backend, {}).setdefault(name, {}).setdefault(int(period), {})[field] = data[key]
        return result


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--periods", type=int, nargs="+", default=[1, 2, 5, 10, 30, 50, 100, 200, 300])
    parser.add_argument("--no-baseline", action="store_true", help="skip the baseline-CPU programs")
    parser.add_argument("--dump", help=argparse.SUPPRESS)  # the baseline subprocess's output file
    args = parser.parse_args(argv)
    periods = sorted(set(args.periods))
    if args.dump:
        arrays = {
            f"{backend}/{name}/{period}/{field}": value
            for backend in BACKENDS
            for name, env_id in SCENARIOS.items()
            for period, fields in rollout(env_id, backend, periods).items()
            for field, value in fields.items()
        }
        np.savez(args.dump, **arrays)
        return
    import numba
    import torch

    print(f"numpy {np.__version__}, numba {numba.__version__}, torch {torch.__version__}")
    capability = torch.backends.cpu.get_cpu_capability()
    print(f"this machine: numba for {numba.config.CPU_NAME or 'the host CPU'}, torch's {capability} kernels")
    baseline = {} if args.no_baseline else _baseline_rollouts(periods)
    envelope: dict[str, dict[str, list[float]]] = {}
    for name, env_id in SCENARIOS.items():
        steps_per_period = _simulator(env_id, "numba").steps_for(0.1)
        native = rollout(env_id, "numba", periods)
        programs = {backend: rollout(env_id, backend, periods) for backend in BACKENDS[1:]}
        programs.update({f"{backend}@baseline": runs[name] for backend, runs in baseline.items()})
        print(f"\n{name} ({env_id}, {steps_per_period} steps a period): difference to this machine's numba, in eps")
        fields = list(native[periods[0]])
        print(f"{'program':<16} {'steps':>6}  " + "".join(f"{f:>18}" for f in fields))
        in_eps = {f: {} for f in fields}  # field -> program -> [difference at each horizon]
        for program, states in programs.items():
            for period in periods:
                row = {f: relative_difference(states[period][f], native[period][f]) / EPS for f in fields}
                for f, value in row.items():
                    in_eps[f].setdefault(program, []).append(value)
                print(f"{program:<16} {period * steps_per_period:>6}  " + "".join(f"{row[f]:18.3g}" for f in fields))
        steps = np.array(periods) * steps_per_period
        for f, by_program in in_eps.items():
            envelope.setdefault(name, {})[f] = affine_envelope(steps, np.array(list(by_program.values())).max(axis=0))
    print("\nthe envelope (floor, per_step) [eps] of every program's difference, per scenario and field (DRIFT):")
    for name, fields in envelope.items():
        print(f"    {json.dumps(name)}: {json.dumps(fields)},")


if __name__ == "__main__":
    main()
