"""Documented gain search for :class:`baselines.classical.PDController` on the nominal task.

``python -m baselines.tune_pd`` prints every stage and the chosen gains; the defaults
``TUNED_KP``, ``TUNED_KD`` of :mod:`baselines.classical` are its result.

Task and score: the env's own task (``riser_gym.envs.task.RiserTask`` with the default
``TaskConfig`` of ``RiserVessel3D-v0``: the paper's case, 0.1 s control period, 1000 steps =
100 s, force limits ``(1e7, 1e7, 2e6)`` N), driven through :meth:`PDController.predict` on
the env's observation. The score is the env's: the episode's total cost, the sum over
steps of ``w_x * mean-square displacement + w_u |a|^2 + w_du |a - a_prev|^2``. It is a sum
over the three axes of per-axis shares (the mean of ``p^2``, ``q^2`` or ``r^2`` over the riser,
and that axis's action terms), which the search uses.

Search:
1. Grid. The axes are nearly decoupled (the coupling is of second order in the slopes), so
   one batched run puts the same ``(kp, kd)`` on all three axes for every point of a log
   grid, ``kp`` in ``10^4 .. 10^7.5`` N/m and ``kd`` in ``10^5 .. 10^8`` N s/m (quarter
   decades), and each axis takes the grid point minimising its own share of the score.
2. Coordinate refinement on the total score: each of the six gains in turn is multiplied by
   ``10^{+-step}`` (all twelve candidates in one batched run), the best move is kept, and
   ``step`` halves from 1/4 decade to 1/16 when no move helps.
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np

from baselines.classical import PDController

__all__ = ["axis_scores", "tune"]

EPISODE_STEPS = 1000


def axis_scores(kp: np.ndarray, kd: np.ndarray, steps: int = EPISODE_STEPS) -> np.ndarray:
    """Per-axis shares ``(n, 3)`` of the env's episode score for PD gains ``kp, kd`` ``(n, 3)``.

    A diverged or terminated episode scores ``inf``.
    """
    from riser_gym.envs.task import RiserTask, TaskConfig

    kp, kd = np.atleast_2d(kp), np.atleast_2d(kd)
    n = kp.shape[0]
    config = TaskConfig(max_episode_steps=steps)
    task = RiserTask(n, config)
    rngs = [np.random.default_rng(e) for e in range(n)]
    observation, _ = task.reset(np.arange(n), rngs)
    policy = PDController(kp=kp, kd=kd, scales=config.scales, limits=config.limits, control_dt=config.control_dt)
    weights = np.full(config.n_elements + 1, 1.0 / config.n_elements)  # trapezoid, as the env
    weights[[0, -1]] *= 0.5
    shares = np.zeros((n, 3))
    previous = np.zeros((n, 3))
    failed = np.zeros(n, dtype=bool)
    for _ in range(steps):
        action, _ = policy.predict(observation)
        observation, _, terminated, _, _ = task.step(action, rngs)
        applied = np.clip(action, -1.0, 1.0)
        x = np.nan_to_num(task.sim.displacement)
        shares += config.displacement_weight * np.einsum("eij,eij,j->ei", x, x, weights)
        shares += config.effort_weight * applied**2 + config.rate_weight * (applied - previous) ** 2
        previous = applied
        failed |= terminated
    shares[failed] = np.inf
    return shares


def tune(steps: int = EPISODE_STEPS, verbose: bool = True) -> tuple[np.ndarray, np.ndarray, float]:
    """Run the search; returns ``(kp, kd, score)``."""
    start = time.perf_counter()
    log_kp = np.arange(4.0, 7.5 + 1e-9, 0.25)
    log_kd = np.arange(5.0, 8.0 + 1e-9, 0.25)
    grid = np.array(list(itertools.product(log_kp, log_kd)))
    kp = np.repeat(10.0 ** grid[:, :1], 3, axis=1)
    kd = np.repeat(10.0 ** grid[:, 1:], 3, axis=1)
    shares = axis_scores(kp, kd, steps)
    best = np.argmin(shares, axis=0)
    best_kp, best_kd = kp[best, [0, 1, 2]], kd[best, [0, 1, 2]]
    if verbose:
        print(f"stage 1: {len(grid)}-point grid ({time.perf_counter() - start:.1f} s)")
        for axis, name in enumerate("pqr"):
            print(
                f"  axis {name}: kp = {best_kp[axis]:.3g} N/m, kd = {best_kd[axis]:.3g} N s/m, "
                f"share {shares[best[axis], axis]:.4g}"
            )
    score = float(np.sum(axis_scores(best_kp, best_kd, steps)))
    if verbose:
        print(f"  total score {score:.4g}")
        print("stage 2: coordinate refinement")
    step = 0.25
    while step >= 1 / 16 - 1e-12:
        gains = np.concatenate([best_kp, best_kd])
        candidates = []
        for index, sign in itertools.product(range(6), (-1.0, 1.0)):
            g = gains.copy()
            g[index] *= 10.0 ** (sign * step)
            candidates.append(g)
        candidates = np.array(candidates)
        totals = np.sum(axis_scores(candidates[:, :3], candidates[:, 3:], steps), axis=1)
        k = int(np.argmin(totals))
        if totals[k] < score * (1.0 - 1e-4):
            score = float(totals[k])
            best_kp, best_kd = candidates[k, :3], candidates[k, 3:]
            if verbose:
                print(f"  step 10^{step:.4g}: kp = {best_kp.round(-3)}, kd = {best_kd.round(-3)}, score {score:.4g}")
        else:
            step /= 2.0
    if verbose:
        print(f"done in {time.perf_counter() - start:.1f} s; score {score:.4g}")
        print(f"TUNED_KP = ({', '.join(f'{v:.3g}' for v in best_kp)})")
        print(f"TUNED_KD = ({', '.join(f'{v:.3g}' for v in best_kd)})")
    return best_kp, best_kd, score


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=EPISODE_STEPS, help="episode length [control steps]")
    args = parser.parse_args(argv)
    tune(args.steps)


if __name__ == "__main__":
    main()
