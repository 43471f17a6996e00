"""Simulator speed: the numba kernel against the plain-numpy reference, side by side.

    python benchmarks/simulator.py [--repeats 5]

Prints node-updates per second (num_envs x nodes x internal steps / s) for batches of 1, 16
and 256 risers, and the microseconds one riser takes to advance 0.1 s at the default grid
(100 elements, dt = 0.01 s: 10 internal steps). Each figure is the best of ``--repeats``
timed runs (the least disturbed by other load on a shared machine).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

from riser_gym import RiserSimulator
from riser_gym.simulator import PARALLEL_THRESHOLD


def best_seconds_per_advance(sim: RiserSimulator, repeats: int, min_time: float = 0.2) -> float:
    force = np.zeros((sim.num_envs, 3))
    sim.advance(force, 0.1)  # compile / warm up
    calls = 1
    while True:  # size the inner loop so that one timing lasts at least min_time
        start = time.perf_counter()
        for _ in range(calls):
            sim.advance(force, 0.1)
        if time.perf_counter() - start >= min_time:
            break
        calls *= 2
    best = np.inf
    for _ in range(repeats):
        sim.reset()
        start = time.perf_counter()
        for _ in range(calls):
            sim.advance(force, 0.1)
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5, help="timed runs per figure (best is kept)")
    args = parser.parse_args()
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
        f"multi-threaded kernel from {PARALLEL_THRESHOLD} envs"
    )
    print(f"{'num_envs':>8} | {'numba node-upd/s':>16} | {'numpy node-upd/s':>16} | {'ratio':>6}")
    single = {}
    for num_envs in (1, 16, 256):
        rates = {}
        for backend in ("numba", "numpy"):
            sim = RiserSimulator(num_envs=num_envs, backend=backend)
            seconds = best_seconds_per_advance(sim, args.repeats)
            node_updates = num_envs * (sim.n_elements + 1) * sim.steps_for(0.1)
            rates[backend] = node_updates / seconds
            if num_envs == 1:
                single[backend] = seconds
        print(
            f"{num_envs:>8} | {rates['numba']:>16.3g} | {rates['numpy']:>16.3g} | "
            f"{rates['numba'] / rates['numpy']:>5.1f}x"
        )
    print(
        f"one riser advancing 0.1 s: numba {single['numba'] * 1e6:.1f} us, numpy {single['numpy'] * 1e6:.1f} us "
        f"({single['numpy'] / single['numba']:.1f}x)"
    )


if __name__ == "__main__":
    main()
