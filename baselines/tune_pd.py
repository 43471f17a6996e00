"""Documented gain search for :class:`baselines.classical.PDController` on the nominal task.

``python -m baselines.tune_pd`` prints every stage and the chosen gains (the defaults
``TUNED_KP``, ``TUNED_KD`` of :mod:`baselines.classical` are its result).

Task: the paper's case (initial shape ``10 s / l``, Section IV's vessel disturbances, the
``"current"`` distributed load), 100 s, as the env runs it: control period 0.1 s, top-end
samples, backward-difference rates, forces clipped to the default :class:`ForceLimits`.
Cost: the mean over time and over the riser's nodes of ``p^2 + q^2 + r^2`` [m^2].

Search:
1. Grid. The three axes are nearly decoupled (the coupling is of second order in the
   slopes), so one batched run puts the same ``(kp, kd)`` on all three axes for every point
   of a log grid, ``kp`` in ``10^4 .. 10^7.5`` N/m and ``kd`` in ``10^5 .. 10^8`` N s/m
   (quarter decades), and each axis takes the grid point minimising its own share of the
   cost (the mean of ``p^2``, ``q^2`` or ``r^2``).
2. Coordinate refinement on the full cost: each of the six gains in turn is multiplied by
   ``10^{+-step}`` (all candidates of a sweep in one batched run) and the best move kept;
   ``step`` halves from 1/4 decade to 1/16 when no move helps.
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np

from baselines.classical import PDController
from baselines.rollout import run_closed_loop
from riser_gym.measurements import ForceLimits
from riser_gym.simulator import RiserSimulator

__all__ = ["axis_costs", "tune"]

HORIZON = 100.0
CONTROL_DT = 0.1


def axis_costs(kp: np.ndarray, kd: np.ndarray, horizon: float = HORIZON) -> np.ndarray:
    """Per-axis mean-square displacement [m^2], ``(n, 3)``, of PD gains ``kp, kd`` ``(n, 3)``."""
    kp, kd = np.atleast_2d(kp), np.atleast_2d(kd)
    sim = RiserSimulator(num_envs=kp.shape[0])
    controller = PDController(kp=kp, kd=kd, control_dt=CONTROL_DT)
    limits = ForceLimits().vector()
    # the runner reports the total; the per-axis split needs the field, sampled at 1 s
    result = run_closed_loop(sim, controller, horizon, CONTROL_DT, force_limits=limits, record_dt=1.0)
    squares = np.mean(result["displacement"] ** 2, axis=(1, 3))
    squares[~np.isfinite(result["mean_square"])] = np.inf
    return squares


def tune(horizon: float = HORIZON, verbose: bool = True) -> tuple[np.ndarray, np.ndarray, float]:
    """Run the search; returns ``(kp, kd, cost)``."""
    start = time.perf_counter()
    log_kp = np.arange(4.0, 7.5 + 1e-9, 0.25)
    log_kd = np.arange(5.0, 8.0 + 1e-9, 0.25)
    grid = np.array(list(itertools.product(log_kp, log_kd)))
    kp = np.repeat(10.0 ** grid[:, :1], 3, axis=1)
    kd = np.repeat(10.0 ** grid[:, 1:], 3, axis=1)
    costs = axis_costs(kp, kd, horizon)
    best = np.argmin(costs, axis=0)
    best_kp = kp[best, [0, 1, 2]]
    best_kd = kd[best, [0, 1, 2]]
    if verbose:
        print(f"stage 1: {len(grid)}-point grid ({time.perf_counter() - start:.1f} s)")
        for axis, name in enumerate("pqr"):
            print(
                f"  axis {name}: kp = {best_kp[axis]:.3g} N/m, kd = {best_kd[axis]:.3g} N s/m, "
                f"mean {name}^2 = {costs[best[axis], axis]:.4g} m^2"
            )
    cost = float(np.sum(axis_costs(best_kp, best_kd, horizon)))
    if verbose:
        print(f"  full cost {cost:.4g} m^2")
    step = 0.25
    while step >= 1 / 16 - 1e-12:
        gains = np.concatenate([best_kp, best_kd])
        candidates = []
        for index, sign in itertools.product(range(6), (-1.0, 1.0)):
            g = gains.copy()
            g[index] *= 10.0 ** (sign * step)
            candidates.append(g)
        candidates = np.array(candidates)
        totals = np.sum(axis_costs(candidates[:, :3], candidates[:, 3:], horizon), axis=1)
        k = int(np.argmin(totals))
        if totals[k] < cost * (1.0 - 1e-4):
            cost = float(totals[k])
            best_kp, best_kd = candidates[k, :3], candidates[k, 3:]
            if verbose:
                print(f"  step 10^{step:.4g}: kp = {best_kp}, kd = {best_kd}, cost {cost:.4g} m^2")
        else:
            step /= 2.0
    if verbose:
        print(f"done in {time.perf_counter() - start:.1f} s")
        print(f"TUNED_KP = ({', '.join(f'{v:.3g}' for v in best_kp)})")
        print(f"TUNED_KD = ({', '.join(f'{v:.3g}' for v in best_kd)})")
    return best_kp, best_kd, cost


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=float, default=HORIZON, help="episode length [s]")
    args = parser.parse_args(argv)
    tune(args.horizon)


if __name__ == "__main__":
    main()
