"""The training curve of gradient-trained policies (``python -m agents.apg``): the cost per step
of each window against wall-clock, smoothed over one episode's windows.

    python -m results.apg_curve                            # results/curves/apg.png: the manifest's
    python -m results.apg_curve <out.png> <apg run dir> [...]

The first form draws every model of the families of ``results/experiments.yaml`` with
``curves: apg``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np


def main(out: str, runs: list[str]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5), dpi=100)
    for run in runs:
        curve = json.loads((Path(run) / "curve.json").read_text())
        config = json.loads((Path(run) / "apg.json").read_text())
        per_episode = max(1, 1000 // config["window"])
        cost = np.array([c["window_cost_per_step"] for c in curve])
        wall = np.array([c["wall_s"] for c in curve])
        smooth = np.convolve(cost, np.ones(per_episode) / per_episode, mode="valid")
        ax.plot(wall[per_episode - 1 :], smooth, label=Path(run).name)
    ax.set_xlabel("wall-clock [s] (2-core machine)")
    ax.set_ylabel("training cost per step (episode mean)")
    ax.set_yscale("log")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    print(f"wrote {out}")


def manifest_runs() -> list[str]:
    """The APG model directories the manifest asks curves of, in its order."""
    from results.manifest import load

    return [
        str(d) for e in load().experiments.values() if e.curves == "apg" for env in e.envs for d in e.model_dirs(env)
    ]


if __name__ == "__main__":
    if len(sys.argv) > 1:
        main(sys.argv[1], sys.argv[2:])
    else:
        from results.manifest import RESULTS

        main(str(RESULTS / "curves" / "apg.png"), manifest_runs())
