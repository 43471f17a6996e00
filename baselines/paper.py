"""Reproduction of the paper's simulation study (Section IV): ``python -m baselines.paper``.

Three cases on the paper's system (Section IV parameters, initial shape ``10 s / l``, the
vessel disturbances ``d_p, d_q, d_r`` and the project's ``"current"`` distributed load, since
the paper's [36] loads are not printed): no control, the proposed law (14)-(21) and the sgn
law (58)-(61), each run at the simulator's own step (``dt = 0.01 s``) with the measured
top-end signals and backward-difference rates (Remark 1), forces unclipped (the paper has no
actuator limits). For reference two more rows run the tuned PD baseline and the LQG
controller (:mod:`baselines.lqg`) the way the env does (0.1 s hold, forces clipped to the
default limits); they are not in the paper.

Writes into ``--out`` (default ``runs/paper``): ``fig02_none_p.png`` ... ``fig10_sgn_r.png``
(3-D offsets over ``(s, t)``, Figs. 2-10), ``fig11_proposed_u.png`` ... ``fig16_sgn_w.png``
(control inputs, Figs. 11-16), the overviews ``surfaces.png`` and ``inputs.png``,
``inputs_zoom.png`` (the two seconds where the sgn law's ``u`` varies most), and
``metrics.md`` / ``metrics.json``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from baselines.adaptive import AdaptiveRobustController, SgnAdaptiveController
from baselines.classical import PDController, ZeroController
from baselines.rollout import run_closed_loop
from riser_gym.measurements import ForceLimits
from riser_gym.simulator import RiserSimulator

__all__ = ["CASES", "metrics", "run_study"]

#: ``name -> (label, paper figure numbers of p, q, r surfaces, of u, v, w inputs)``.
CASES = {
    "none": ("no control", (2, 3, 4), None),
    "proposed": ("proposed law (14)-(21)", (5, 6, 7), (11, 12, 13)),
    "sgn": ("sgn law (58)-(61)", (8, 9, 10), (14, 15, 16)),
}
AXES = "pqr"
INPUTS = "uvw"
WINDOW = 20.0  # [s] length of the early and late metric windows
ZOOM = 2.0  # [s] length of the zoomed view of the inputs


def chattering_window(result: dict, length: float = ZOOM) -> float:
    """Start [s] of the ``length``-second window where ``u`` varies most (env 0)."""
    t, u = result["t_control"], result["force"][0][:, 0]
    steps = max(1, round(length / (t[1] - t[0])))
    variation = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(u)))])
    windowed = variation[steps:] - variation[:-steps]
    return float(np.round(t[int(np.argmax(windowed))], 1))


def _controller(name: str):
    return {"none": ZeroController, "proposed": AdaptiveRobustController, "sgn": SgnAdaptiveController}[name]()


def metrics(result: dict, horizon: float, window: float = WINDOW) -> dict:
    """The metrics table's row of one run (env 0 of ``result``)."""
    t = result["t_field"]
    field = result["displacement"][0]  # (J, 3, N + 1)
    force = result["force"][0]
    early, late = t <= window + 1e-9, t >= horizon - window - 1e-9
    row = {}
    for label, mask in (("early", early), ("late", late)):
        part = field[mask]
        row[f"max_{label}"] = np.max(np.abs(part), axis=(0, 2)).tolist()
        row[f"rms_{label}"] = np.sqrt(np.mean(part**2, axis=(0, 2))).tolist()
    row["peak_force"] = np.max(np.abs(force), axis=0).tolist()
    row["total_variation_per_s"] = (np.sum(np.abs(np.diff(force, axis=0)), axis=0) / horizon).tolist()
    if "mass_estimate" in result:
        row["final_mass_estimate"] = float(result["mass_estimate"][0, -1])
        row["final_disturbance_bound_estimate"] = result["disturbance_bound_estimate"][0, -1].tolist()
    return row


def run_study(horizon: float = 100.0, exact_rates: bool = False, record_dt: float = 0.1) -> dict:
    """Run the cases; returns ``{name: (result, metrics row)}``, with the PD and LQG reference rows."""
    from baselines.lqg import LQGController

    out = {}
    for name in [*CASES, "pd", "lqg"]:
        sim = RiserSimulator()
        if name in ("pd", "lqg"):
            controller = PDController() if name == "pd" else LQGController()
            result = run_closed_loop(
                sim, controller, horizon, 0.1, force_limits=ForceLimits().vector(), record_dt=record_dt
            )
        else:
            result = run_closed_loop(sim, _controller(name), horizon, exact_rates=exact_rates, record_dt=record_dt)
        out[name] = (result, metrics(result, horizon))
    return out


def _fmt(values, digits: int = 3) -> str:
    return " / ".join(f"{v:.{digits}g}" for v in values)


def metrics_markdown(study: dict, horizon: float) -> str:
    """The metrics table, one row per case, each cell ``p / q / r`` (or ``u / v / w``)."""
    labels = {
        **{k: v[0] for k, v in CASES.items()},
        "pd": "PD, tuned (0.1 s, clipped; not in paper)",
        "lqg": "LQG (0.1 s, clipped; not in paper)",
    }
    lines = [
        f"Early window: t in [0, {WINDOW:g}] s; late window: t in [{horizon - WINDOW:g}, {horizon:g}] s. "
        "Cells are p / q / r (displacement, m, over all nodes) or u / v / w (force).",
        "",
        "| case | max early [m] | max late [m] | RMS early [m] | RMS late [m] | peak force [N] "
        "| TV per s [N/s] | final M_hat [kg] | final D_hat [N] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, (_, row) in study.items():
        mass = f"{row['final_mass_estimate']:.3g}" if "final_mass_estimate" in row else "-"
        bound = _fmt(row["final_disturbance_bound_estimate"]) if "final_mass_estimate" in row else "-"
        lines.append(
            f"| {labels[name]} | {_fmt(row['max_early'])} | {_fmt(row['max_late'])} | "
            f"{_fmt(row['rms_early'])} | {_fmt(row['rms_late'])} | {_fmt(row['peak_force'])} | "
            f"{_fmt(row['total_variation_per_s'])} | {mass} | {bound} |"
        )
    return "\n".join(lines) + "\n"


def _surface(ax, s, t, values, title: str, stride_t: int, stride_s: int) -> None:
    S, T = np.meshgrid(s[::stride_s], t[::stride_t])
    ax.plot_surface(S, T, values[::stride_t, ::stride_s], cmap="viridis", linewidth=0, antialiased=False)
    ax.set_xlabel("s [m]")
    ax.set_ylabel("t [s]")
    ax.set_zlabel("offset [m]")
    ax.set_title(title, fontsize=9)


def write_figures(study: dict, s: np.ndarray, out: Path, dpi: int = 80) -> list[Path]:
    """The paper's Figs. 2-16 as single PNGs, plus the overviews; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    stride_t = max(1, len(study["none"][0]["t_field"]) // 200)
    stride_s = 2
    big = plt.figure(figsize=(13, 11))
    for row, (name, (label, surface_figs, _)) in enumerate(CASES.items()):
        result = study[name][0]
        for axis in range(3):
            values = result["displacement"][0][:, axis, :]
            title = f"Fig. {surface_figs[axis]}: {AXES[axis]}(s, t), {label}"
            fig = plt.figure(figsize=(5, 4))
            _surface(fig.add_subplot(projection="3d"), s, result["t_field"], values, title, stride_t, stride_s)
            path = out / f"fig{surface_figs[axis]:02d}_{name}_{AXES[axis]}.png"
            fig.savefig(path, dpi=dpi, bbox_inches="tight")
            plt.close(fig)
            paths.append(path)
            ax = big.add_subplot(3, 3, 3 * row + axis + 1, projection="3d")
            _surface(ax, s, result["t_field"], values, title, stride_t, stride_s)
    big.tight_layout()
    big.savefig(out / "surfaces.png", dpi=dpi)
    plt.close(big)
    paths.append(out / "surfaces.png")

    zoom_start = chattering_window(study["sgn"][0])
    for zoom in (False, True):
        fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        for name in ("sgn", "proposed"):
            label, _, input_figs = CASES[name]
            result = study[name][0]
            t = result["t_control"]
            keep = (t >= zoom_start) & (t < zoom_start + ZOOM) if zoom else slice(None)
            for axis in range(3):
                axes[axis].plot(t[keep], result["force"][0][keep, axis], lw=0.8, label=label)
                axes[axis].set_ylabel(f"{INPUTS[axis]} [N]")
        for axis in range(3):
            axes[axis].grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("t [s]")
        span = f", t in [{zoom_start:g}, {zoom_start + ZOOM:g}] s" if zoom else ""
        axes[0].set_title("control inputs" + span)
        fig.tight_layout()
        path = out / ("inputs_zoom.png" if zoom else "inputs.png")
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        paths.append(path)

    for name in ("proposed", "sgn"):
        label, _, input_figs = CASES[name]
        result = study[name][0]
        for axis in range(3):
            fig, ax = plt.subplots(figsize=(5, 3))
            ax.plot(result["t_control"], result["force"][0][:, axis], lw=0.6)
            ax.set_xlabel("t [s]")
            ax.set_ylabel(f"{INPUTS[axis]} [N]")
            ax.set_title(f"Fig. {input_figs[axis]}: {INPUTS[axis]}, {label}", fontsize=9)
            ax.grid(alpha=0.3)
            fig.tight_layout()
            path = out / f"fig{input_figs[axis]:02d}_{name}_{INPUTS[axis]}.png"
            fig.savefig(path, dpi=dpi)
            plt.close(fig)
            paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Reproduce the paper's Section IV study.")
    parser.add_argument("--out", type=Path, default=Path("runs/paper"), help="output directory")
    parser.add_argument("--horizon", type=float, default=100.0, help="simulated time per case [s]")
    parser.add_argument("--exact-rates", action="store_true", help="exact top rates, not backward differences")
    parser.add_argument("--no-figures", action="store_true", help="write only the metrics")
    parser.add_argument("--dpi", type=int, default=80)
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    study = run_study(args.horizon, exact_rates=args.exact_rates)
    simulated = time.perf_counter() - start
    table = metrics_markdown(study, args.horizon)
    (args.out / "metrics.md").write_text(table)
    payload = {
        "horizon_s": args.horizon,
        "window_s": WINDOW,
        "exact_rates": args.exact_rates,
        "cases": {name: row for name, (_, row) in study.items()},
        "simulation_wall_s": {name: result["wall_s"] for name, (result, _) in study.items()},
    }
    (args.out / "metrics.json").write_text(json.dumps(payload, indent=2))
    print(table)
    if not args.no_figures:
        paths = write_figures(study, RiserSimulator().s, args.out, dpi=args.dpi)
        print(f"wrote {len(paths)} figures to {args.out}")
    total = time.perf_counter() - start
    print(f"simulation {simulated:.1f} s, total {total:.1f} s (wall clock)")


if __name__ == "__main__":
    main()
