"""The training curve of gradient-trained policies (``python -m agents.apg``): the cost per step
of each window against wall-clock, smoothed over one episode's windows.

    python results/apg_curve.py <out.png> <apg run dir> [...]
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
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
