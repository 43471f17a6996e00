"""Two policies on the same held-out episodes of a suite task, paired: the mean of their
per-episode cost differences with a 95 % bootstrap interval (episodes resampled), and on how
many episodes the first costs less. Read from the committed episodes (``results/suite/``).

    python -m results.paired <env id> <policy> <policy> [--split train]

The docs quote what one design buys over another with it (docs/baselines.md).
"""

from __future__ import annotations

import argparse

import numpy as np

from results.suite import EPISODE_FILES, read_costs


def paired(env_id: str, first: str, second: str, split: str = "test", reps: int = 10_000, seed: int = 0) -> dict:
    """``second``'s cost minus ``first``'s per episode (positive: ``first`` is better), its mean,
    95 % percentile-bootstrap interval and the count of episodes ``first`` wins; a ``ValueError``
    naming a policy the task's episodes file has not scored, or episodes the two do not share."""
    costs = read_costs(env_id, split)
    for name in (first, second):
        if name not in costs:
            raise ValueError(f"{name!r} is not scored on {env_id} ({split} split); scored: {sorted(costs)}")
    if sorted(costs[first]) != sorted(costs[second]):
        raise ValueError(f"{first!r} and {second!r} are scored on different episodes of {env_id}")
    episodes = sorted(costs[first])
    difference = np.array([costs[second][e] - costs[first][e] for e in episodes])
    rng = np.random.default_rng(seed)
    means = difference[rng.integers(0, len(difference), size=(reps, len(difference)))].mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return {
        "first": first,
        "second": second,
        "first_cost": float(np.mean([costs[first][e] for e in episodes])),
        "second_cost": float(np.mean([costs[second][e] for e in episodes])),
        "difference": float(difference.mean()),
        "interval": [float(low), float(high)],
        "first_better": int(np.sum(difference > 0)),
        "episodes": len(episodes),
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("env_id")
    parser.add_argument("first")
    parser.add_argument("second")
    parser.add_argument("--split", choices=list(EPISODE_FILES), default="test")
    args = parser.parse_args(argv)
    try:
        r = paired(args.env_id, args.first, args.second, args.split)
    except ValueError as error:  # a bad task, policy or split: one line, as the CLIs answer
        parser.exit(2, f"results.paired: error: {error}\n")
    print(
        f"{args.env_id} ({args.split} split, {r['episodes']} episodes): {r['first']} {r['first_cost']:.3f}, "
        f"{r['second']} {r['second_cost']:.3f}; {r['second']} minus {r['first']} {r['difference']:.3f} "
        f"[{r['interval'][0]:.3f}, {r['interval'][1]:.3f}]; {r['first']} better on {r['first_better']}"
    )


if __name__ == "__main__":
    main()
