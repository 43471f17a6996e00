"""The clairvoyant bound ``J_clair`` of a task, per test episode: how much is left to win.

For each held-out episode (the task's test split, seeds ``20000, 20001, ...``) the least cost
found by a controller that knows the episode's whole future (the plant draw, the vessel
forcing, the current, the wake's initial state, the heave), needs no sensors, and whose
commands still pass through the task's thrusters (delay, saturation, rate limit, lag): a
trajectory optimisation of the episode's open-loop action sequence (``T`` control periods x 3
axes, each entry in ``[-1, 1]``, one decision per period as the env takes it) through the
differentiable torch model (:class:`agents.apg.TorchTask`, which replays the env's cost
arithmetic on :mod:`riser_gym.torch_backend`):

    minimise  sum_k  w_x msd(x_k) + w_u |a_k|^2 + w_du |a_k - a_{k-1}|^2   over a in [-1, 1]^(T x 3)

with L-BFGS-B (scipy; the box is the action space itself, so the optimum may sit on it, as
saturating commands do), warm-started from the task's best model-based design's actions
(:data:`TASK_REFERENCES`) and, at the end, from the full-information reference's (:func:`finish`:
a causal policy's commands are an open-loop plan too). A task's episodes are one torch batch
(their costs are independent, so the summed objective's gradient is each episode's own). The search runs in chunks of
``--chunk`` L-BFGS iterations; each chunk restarts L-BFGS (fresh curvature memory) from the best
actions found so far, per episode (any evaluated point of an episode is a feasible open-loop
plan, so the per-episode minimum over all evaluations is a valid bound). The state is written
after every chunk: a killed run loses at most one chunk and the same command continues it.

The least cost found is an upper estimate of the true open-loop optimum (a local search) and a
lower reference for every causal controller: a policy that scores below it on an episode is a
bug in one of them (``tests/results/test_bounds.py`` checks every committed episode).

Crashes are not in the torch model (it has no displacement limit); every plan is replayed in the
env (``gym.make(id, split="test")``, the episode's seed, open loop) and the env's cost is what
is reported (``replay_cost``; a plan that crashed would be charged there).

``python -m results.bounds <task id> [--episodes N] [--iterations K]`` writes
``results/bounds/<name>.npz`` (the plans, compressed, and the convergence: every evaluation's
per-episode cost) and ``<name>.json`` (the summary), and regenerates ``results/bounds.md``.
``--loads-off`` runs the nominal task without its vessel forcing and current (the validation
against :func:`baselines.lqg.lq_optimal_cost`).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

BOUNDS_DIR = Path(__file__).resolve().parent / "bounds"
PAGE = Path(__file__).resolve().parent / "bounds.md"
FIGURE = Path(__file__).resolve().parent / "bounds.png"

#: The best model-based design per ``(scenario, suite version)`` (results/suite.md; on the v2 VIV
#: cost zero control, results/studies/mechanism.md): the warm start of the search, and the design
#: whose headroom the page reports; and the full-information reference beside it
#: (:mod:`baselines.full_information`). Scenario ``None``: the base tasks.
TASK_REFERENCES = {
    (None, 1): ("lqg", "lqg_full"),
    ("actuator", 1): ("lqg_actuator", "lqg_actuator_full"),
    ("sensor_faults", 1): ("lqg_faults", "lqg_full"),
    ("viv", 1): ("lqg_wake", "lqg_wake_full"),
    ("heave", 1): ("lqg_heave", "lqg_heave_full"),
    ("actuator", 2): ("lqg_actuator", "lqg_actuator_full"),
    ("sensor_faults", 2): ("lqg_faults", "lqg_full"),
    ("viv", 2): ("zero", "lqg_vibration_full"),
    ("heave", 2): ("lqg_heave", "lqg_heave_full"),
    ("offshore", 2): ("lqg_offshore", "lqg_offshore_full"),
}
#: The env kwargs of ``--loads-off``: the nominal task without vessel forcing and current.
LOADS_OFF = {"vessel_disturbance": "none", "distributed_load": "none"}


def task_kwargs(env_id: str, env_kwargs: dict | None = None) -> dict:
    """The kwargs a bound's episodes are made with: the test split on a suite task."""
    from riser_gym.protocol import evaluation_split

    split = evaluation_split(env_id)
    return {**({"split": split} if split else {}), **(env_kwargs or {})}


def scenario_of(env_id: str) -> str | None:
    from riser_gym.registration import suite_env_ids

    return suite_env_ids().get(env_id, {}).get("scenario")


def references_of(env_id: str) -> tuple[str, str]:
    """``(design, full-information reference)`` of ``env_id`` (:data:`TASK_REFERENCES`)."""
    from riser_gym.registration import suite_env_ids

    kwargs = suite_env_ids().get(env_id, {})
    return TASK_REFERENCES[kwargs.get("scenario"), kwargs.get("suite_version", 1)]


def make_episodes(env_id: str, seeds, env_kwargs: dict | None = None):
    """A native vector env of ``len(seeds)`` episodes (consecutive seeds), reset."""
    import riser_gym  # noqa: F401  (registers the ids)

    seeds = [int(s) for s in seeds]
    if seeds != list(range(seeds[0], seeds[0] + len(seeds))):
        raise ValueError(f"the episodes of one batch have consecutive seeds, got {seeds}")
    vec = gym.make_vec(env_id, num_envs=len(seeds), **task_kwargs(env_id, env_kwargs))
    vec.reset(seed=seeds[0])
    return vec


def horizon_of(vec) -> int:
    return int(vec.unwrapped.task.config.max_episode_steps or 1000)


def policy_actions(env_id: str, policy: str, seeds, env_kwargs: dict | None = None, horizon: int | None = None):
    """``(actions (n, T, 3), costs (n,))``: the commands (clipped to the action space) the
    baseline or full-information reference ``policy`` gives on the episodes, and the env's
    episode costs (a crash's included)."""
    from baselines.full_information import REFERENCES
    from baselines.registry import baseline_class

    vec = make_episodes(env_id, seeds, env_kwargs)
    observation, _ = vec.unwrapped.reset(seed=int(seeds[0]))
    law = (REFERENCES[policy] if policy in REFERENCES else baseline_class(policy)).from_env(vec)
    n, horizon = len(seeds), horizon or horizon_of(vec)
    actions, total = np.zeros((n, horizon, 3)), np.zeros(n)
    done = np.zeros(n, dtype=bool)
    start = np.ones(n, dtype=bool)
    for k in range(horizon):
        action, _ = law.predict(observation, episode_start=start)
        start[:] = False
        actions[:, k] = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        observation, reward, terminated, truncated, _ = vec.unwrapped.step(actions[:, k])
        total += np.where(done, 0.0, -reward)
        done |= terminated | truncated
    vec.close()
    return actions, total


def torch_costs(vec, actions):
    """Per-episode costs ``(n,)`` (a torch tensor, differentiable in ``actions``) of the open-loop
    ``actions`` ``(n, T, 3)`` on the torch model of ``vec``'s episodes (reset, not stepped)."""
    from agents.apg import TorchTask
    from riser_gym import torch_backend

    task = TorchTask(vec)  # fresh thrusters: idle, as at the env's reset
    state = torch_backend.state_of(vec.unwrapped.task.sim)
    total, previous = 0.0, None
    for k in range(actions.shape[1]):
        action = actions[:, k]
        state = task.advance(state, task.applied_force(action))
        total = total + task.cost(state["x"], action, previous)
        previous = action
    return total


def replay(env_id: str, seed: int, actions: np.ndarray, env_kwargs: dict | None = None) -> tuple[float, bool]:
    """``(cost, terminated)`` of the open-loop ``actions`` ``(T, 3)`` in ``gym.make(env_id)``
    (the test split on a suite task) from ``reset(seed=seed)``."""
    import riser_gym  # noqa: F401

    env = gym.make(env_id, **task_kwargs(env_id, env_kwargs))
    env.reset(seed=int(seed))
    total, crashed = 0.0, False
    for action in actions:
        _, reward, terminated, truncated, _ = env.step(np.asarray(action, dtype=np.float32))
        total -= reward
        if terminated or truncated:
            crashed = bool(terminated)
            break
    env.close()
    return total, crashed


def name_of(env_id: str, loads_off: bool) -> str:
    return f"{env_id}_loads_off" if loads_off else env_id


def _read_state(path: Path) -> dict | None:
    if not path.exists():
        return None
    with np.load(path, allow_pickle=False) as data:
        state = {key: data[key] for key in data.files}
    state["settings"] = json.loads(str(state["settings"]))
    return state


def _write_state(path: Path, state: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(path.stem + ".partial.npz")
    arrays = {k: v for k, v in state.items() if k != "settings"}
    np.savez_compressed(temporary, settings=json.dumps(state["settings"], sort_keys=True), **arrays)
    os.replace(temporary, path)  # atomic: a killed write leaves the previous chunk's state


def optimise(
    env_id: str,
    episodes: int = 4,
    iterations: int = 60,
    chunk: int = 15,
    first_seed: int = 20_000,
    loads_off: bool = False,
    out: Path = BOUNDS_DIR,
    log=print,
    horizon: int | None = None,
    start_from: str | None = None,
) -> dict:
    """Run (or continue) the search of ``env_id``'s bound on ``episodes`` test episodes up to
    ``iterations`` L-BFGS iterations in all; returns the state written to ``out/<name>.npz``.
    ``horizon``: the first periods of the episodes only (``None``: the whole episode; the tests'
    short runs). ``start_from``: another task whose committed plans (``out/<start_from>.npz``, the
    same seeds) are a second start; a task with the same plant and thrusters (the sensor faults act
    on the sensors only, so ``RiserSensorFaultsHard-v1``'s plant is the random task's, seed by seed)
    shares its optimisation problem, and its plans replay to the same cost."""
    import scipy.optimize
    import torch

    torch.set_num_threads(1)
    env_kwargs = LOADS_OFF if loads_off else {}
    if loads_off and env_id != "RiserVessel3D-v1":
        raise ValueError("--loads-off is the nominal task's validation (RiserVessel3D-v1)")
    design = references_of(env_id)[0]
    seeds = np.arange(first_seed, first_seed + episodes)
    settings = {"env": env_id, "env_kwargs": env_kwargs, "seeds": seeds.tolist(), "design": design}
    if horizon is not None:
        settings["horizon"] = int(horizon)
    if start_from is not None:
        settings["start_from"] = start_from
    path = out / f"{name_of(env_id, loads_off)}.npz"
    state = _read_state(path)
    if state is not None and {k: v for k, v in state["settings"].items() if k != "chunk"} != settings:
        raise ValueError(f"{path} was written with {state['settings']}, this run asks {settings}: remove it or match")
    if state is None:
        begin = time.perf_counter()
        actions, costs = policy_actions(env_id, design, seeds, env_kwargs, horizon)
        wall = time.perf_counter() - begin
        state = {
            "settings": settings,
            "seeds": seeds,
            "design_actions": actions,
            "design_cost": costs,
            "actions": actions.copy(),
            "best_cost": np.full(episodes, np.inf),
            "history": np.zeros((0, episodes)),  # every evaluation's per-episode torch cost
            "chunk_ends": np.zeros(0, dtype=np.int64),  # the evaluation count at each chunk's end
            "iterations": np.array(0),
            "wall_s": np.array(wall),
        }
        log(f"{env_id}: {design} costs {np.round(costs, 3).tolist()} (env, {wall:.0f} s)")
    vec = make_episodes(env_id, seeds, env_kwargs)
    shape = state["actions"].shape
    history = list(state["history"])
    best, best_cost = state["actions"].copy(), state["best_cost"].copy()
    starts = [] if len(history) else [state["design_actions"]]
    if start_from is not None:
        other = _read_state(out / f"{start_from}.npz")
        if other is None or other["settings"]["seeds"] != settings["seeds"] or other["actions"].shape != shape:
            raise ValueError(f"--start-from {start_from}: no committed plans of the same seeds and horizon in {out}")
        if int(state.get("start_from_evaluations", -1)) != len(other["history"]):  # its plans are new here
            starts.append(other["actions"])
            state["start_from_evaluations"] = np.array(len(other["history"]))

    def objective(flat: np.ndarray):
        actions = torch.tensor(flat.reshape(shape), dtype=torch.float64, requires_grad=True)
        per_episode = torch_costs(vec, actions)
        per_episode.sum().backward()
        values = per_episode.detach().numpy()
        history.append(values)
        better = values < best_cost
        best[better], best_cost[better] = flat.reshape(shape)[better], values[better]
        return float(values.sum()), actions.grad.numpy().ravel().copy()

    if starts:  # the starts' costs on the torch model (the first evaluations; later, new plans of start_from)
        for start in starts:
            with torch.no_grad():
                values = torch_costs(vec, torch.as_tensor(start)).numpy()
            history.append(values)
            better = values < best_cost
            best[better], best_cost[better] = start[better], values[better]
        state.update(actions=best.copy(), best_cost=best_cost.copy(), history=np.array(history))
        _write_state(path, state)
        log(f"{env_id}: the starts cost {np.round(np.array(history[-len(starts) :]), 3).tolist()} on the torch model")
    while int(state["iterations"]) < iterations:
        begin = time.perf_counter()
        steps = min(chunk, iterations - int(state["iterations"]))
        result = scipy.optimize.minimize(
            objective,
            best.ravel().copy(),  # a restart from the best plan of each episode
            jac=True,
            method="L-BFGS-B",
            bounds=[(-1.0, 1.0)] * best.size,
            options={"maxiter": steps, "maxfun": 2 * steps + 5, "maxcor": 20, "ftol": 1e-12, "gtol": 1e-9},
        )
        wall = time.perf_counter() - begin
        state.update(
            actions=best.copy(),
            best_cost=best_cost.copy(),
            history=np.array(history),
            chunk_ends=np.append(state["chunk_ends"], len(history)),
            iterations=np.array(int(state["iterations"]) + max(int(result.nit), 1)),
            wall_s=np.array(float(state["wall_s"]) + wall),
        )
        _write_state(path, state)
        log(
            f"{env_id}: {int(state['iterations'])} iterations, {len(history)} evaluations, best "
            f"{np.round(best_cost, 3).tolist()} ({wall:.0f} s this chunk; {result.message})"
        )
        if result.nit < 1:  # converged at the start point: nothing left to search
            break
    vec.close()
    return state


def _offer(env_id: str, state: dict, actions: np.ndarray, env_kwargs: dict) -> None:
    """Evaluate the open-loop plans ``actions`` on the torch model of ``state``'s episodes and take
    each where it costs less than the best found (appended to the history)."""
    import torch

    vec = make_episodes(env_id, state["seeds"], env_kwargs)
    with torch.no_grad():
        values = torch_costs(vec, torch.as_tensor(actions)).numpy()
    vec.close()
    better = values < state["best_cost"]
    state["actions"][better], state["best_cost"][better] = actions[better], values[better]
    state["history"] = np.vstack([state["history"], values])


def finish(env_id: str, loads_off: bool = False, out: Path = BOUNDS_DIR, log=print) -> dict:
    """Score the full-information reference and zero control on the episodes, take their commands
    as the plan of an episode where they cost less than the search's (a causal policy's commands
    are an open-loop plan too: the bound is never above ``J_full`` or ``J_zero``; the summary says
    where ``J_full``'s plan was taken, a sign that the search has not converged there), replay
    every plan in the env, and write ``out/<name>.json``; returns the summary."""
    path = out / f"{name_of(env_id, loads_off)}.npz"
    state = _read_state(path)
    env_kwargs = state["settings"]["env_kwargs"]
    begin = time.perf_counter()
    full = references_of(env_id)[1]
    horizon = state["actions"].shape[1]
    if "full_cost" not in state:  # once: the reference's plans evaluated as a start
        full_actions, full_cost = policy_actions(env_id, full, state["seeds"], env_kwargs, horizon)
        _offer(env_id, state, full_actions, env_kwargs)
        state.update(full_cost=full_cost, full_torch_cost=state["history"][-1])
        _write_state(path, state)
    if "zero_cost" not in state:  # once: zero control's plan (no force) evaluated as a start
        zero_actions, zero_cost = policy_actions(env_id, "zero", state["seeds"], env_kwargs, horizon)
        _offer(env_id, state, zero_actions, env_kwargs)
        state.update(zero_cost=zero_cost)
        _write_state(path, state)
    full_cost = state["full_cost"]
    from_full = state["best_cost"] >= state["full_torch_cost"]  # the search has not beaten J_full's plan
    replays = [replay(env_id, s, a, env_kwargs) for s, a in zip(state["seeds"], state["actions"], strict=True)]
    summary = {
        "env": env_id,
        "env_kwargs": env_kwargs,
        "seeds": state["seeds"].tolist(),
        "design": state["settings"]["design"],
        "design_cost": state["design_cost"].tolist(),
        "clairvoyant_cost": [c for c, _ in replays],
        "torch_cost": state["best_cost"].tolist(),
        "crashed": [c for _, c in replays],
        "plan_is_full_information": from_full.tolist(),
        "iterations": int(state["iterations"]),
        "evaluations": len(state["history"]),
        "optimisation_wall_s": float(state["wall_s"]),
        "start_from": state["settings"].get("start_from"),
        "full_information": full,
        "full_information_cost": full_cost.tolist(),
        "zero_cost": state["zero_cost"].tolist(),
    }
    if loads_off:
        from baselines.lqg import LQGController, lq_optimal_cost

        shape = np.tile(np.linspace(0.0, 10.0, 101), (3, 1))
        summary["lq_optimal_cost"] = lq_optimal_cost(LQGController().axes, shape, state["actions"].shape[1])
    summary["finish_wall_s"] = time.perf_counter() - begin
    (out / f"{name_of(env_id, loads_off)}.json").write_text(json.dumps(summary, indent=1) + "\n")
    log(f"{env_id}: finished in {summary['finish_wall_s']:.0f} s")
    return summary


#: A task whose best design is within this share of its bound is solved (issue 34):
#: ``(J_design - J_clair) / J_design`` below it.
SOLVED_HEADROOM = 0.05


def headroom(summary: dict) -> dict:
    """Means over the episodes: the design's, the full-information, zero control's and the
    clairvoyant cost; the design's headroom ``(J_design - J_clair) / J_design`` with its estimation
    part ``(J_design - J_full) / J_design`` and its preview part ``(J_full - J_clair) / J_design``;
    whether the task is solved (:data:`SOLVED_HEADROOM`); and the design's bound-normalised score
    (:func:`riser_gym.protocol.bound_normalized_score`; ``None`` where the bound is zero control's
    own cost, which leaves no scale)."""
    from riser_gym.protocol import bound_normalized_score

    design = float(np.mean(summary["design_cost"]))
    clair = float(np.mean(summary["clairvoyant_cost"]))
    out = {"design": design, "clairvoyant": clair, "headroom": (design - clair) / design}
    out["solved"] = out["headroom"] < SOLVED_HEADROOM
    if "full_information_cost" in summary:
        full = float(np.mean(summary["full_information_cost"]))
        out.update(full=full, estimation=(design - full) / design, preview=(full - clair) / design)
    if "zero_cost" in summary:
        zero = out["zero"] = float(np.mean(summary["zero_cost"]))
        out["design_score"] = float(bound_normalized_score(design, zero, clair)) if zero > clair else None
    return out


def write_page(out: Path = BOUNDS_DIR, page: Path = PAGE) -> str:
    """``results/bounds.md`` from every summary in ``out``."""
    rows = []
    for path in sorted(out.glob("*.json")):
        s = json.loads(path.read_text())
        h = headroom(s)
        seeds = f"{s['seeds'][0]}-{s['seeds'][-1]}" if len(s["seeds"]) > 1 else str(s["seeds"][0])
        full = f"{h['full']:.2f} (`{s['full_information']}`)" if "full" in h else "-"
        split = f"{100 * h['estimation']:.1f} % / {100 * h['preview']:.1f} %" if "full" in h else "-"
        name = path.stem.replace("_loads_off", " (loads off)")
        also = f" (and `{s['start_from']}`'s plans: the same plants)" if s.get("start_from") else ""
        taken = sum(s.get("plan_is_full_information", []))
        if taken:
            also += f"; on {taken} of {len(s['seeds'])} episodes `J_full`'s commands beat the search's plan"
        zero = f"{h['zero']:.2f}" if "zero" in h else "-"
        score = "-" if h.get("design_score") is None else f"{h['design_score']:.2f}"
        solved = "**solved**" if h["solved"] else "no"
        rows.append(
            f"| `{name}` | {seeds} | {zero} | {h['design']:.2f} (`{s['design']}`) | {full} | {h['clairvoyant']:.2f} | "
            f"{100 * h['headroom']:.1f} % | {solved} | {split} | {score} | "
            f"{s['iterations']} / {s['evaluations']}{also} | {s['optimisation_wall_s'] / 60:.0f} min |"
        )
        if "lq_optimal_cost" in s:
            lq = s["lq_optimal_cost"]
            rows.append(
                f"| | | | | | `lq_optimal_cost` {lq:.2f}: the bound is {100 * (h['clairvoyant'] / lq - 1):+.2f} % "
                "from it | | | | | | |"
            )
    text = (
        "# How much is left to win: the clairvoyant bound per task\n\n"
        "Generated by `python -m results.bounds` (module docstring: the method). Per task, on its test "
        "split's first episodes: zero control's mean cost `J_zero`, the best model-based design's `J_design`, "
        "the full-information "
        "reference `J_full` (the design's law on the simulator's true state: what better estimation alone "
        "buys; `baselines/full_information.py`), the clairvoyant bound `J_clair` (the least cost found by "
        "optimising each episode's open-loop action sequence with the whole future known, through the "
        "thrusters, from the design's and `J_full`'s commands, replayed in the env), the headroom "
        "`(J_design - J_clair) / J_design` and its split "
        "into estimation `(J_design - J_full) / J_design` and preview `(J_full - J_clair) / J_design`, "
        f"solved where the headroom is below {100 * SOLVED_HEADROOM:.0f} %, the design's bound-normalised score "
        "`(J_zero - J) / (J_zero - J_clair)` (0 = zero control, 1 = the bound), "
        "L-BFGS iterations / cost evaluations, and the optimisation's wall time on the project's shared "
        "2-core machine (one torch thread, niced, beside other work). The bound is a local search's result: "
        "an upper estimate of the open-loop optimum, so the headroom is a lower estimate of what is left. "
        "The search's convergence per task: [bounds.png](bounds.png).\n\n"
        "| task | seeds | `J_zero` | `J_design` | `J_full` | `J_clair` | headroom | solved | estimation / preview | "
        "design's score | iterations / evaluations | wall time |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n"
        + "\n".join(rows)
        + "\n"
    )
    page.write_text(text)
    return text


def plot_convergence(out: Path = BOUNDS_DIR, path: Path = FIGURE) -> None:
    """``results/bounds.png``: per task, the search's best mean cost so far after each cost
    evaluation relative to the design's (each episode's least cost found up to then, averaged; the
    starts first, the chunks' restarts marked), so the convergence of every committed bound shows."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4), dpi=100)
    for k, summary_path in enumerate(sorted(out.glob("*.json"))):
        state = _read_state(summary_path.with_suffix(".npz"))
        if state is None or not len(state["history"]):
            continue
        best = np.minimum.accumulate(np.minimum(state["history"], state["design_cost"]), axis=0).mean(axis=1)
        relative = best / state["design_cost"].mean()
        ax.plot(np.arange(1, len(relative) + 1), relative, color=f"C{k % 10}", label=summary_path.stem)
        ends = [e for e in state["chunk_ends"] if 0 < e <= len(relative)]
        ax.plot(ends, relative[np.asarray(ends, dtype=int) - 1], "o", color=f"C{k % 10}", ms=3)
    ax.set_xlabel("cost evaluations (dots: a chunk's end, L-BFGS restarted)")
    ax.set_ylabel("best mean cost found / J_design")
    ax.set_title("The clairvoyant bound's search (python -m results.bounds)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("env_id", nargs="?", help="a task id; none: only regenerate results/bounds.md")
    parser.add_argument("--episodes", type=int, default=4, help="test episodes from --first-seed (default: 4)")
    parser.add_argument("--iterations", type=int, default=60, help="L-BFGS iterations in all (default: 60)")
    parser.add_argument("--chunk", type=int, default=15, help="iterations per restart and saved state (default: 15)")
    parser.add_argument("--first-seed", type=int, default=20_000)
    parser.add_argument("--loads-off", action="store_true", help="the nominal task without its loads (validation)")
    parser.add_argument("--start-from", help="another task whose committed plans (same seeds) are a second start")
    args = parser.parse_args(argv)
    if args.env_id is not None:
        begin = time.perf_counter()
        optimise(
            args.env_id,
            args.episodes,
            args.iterations,
            args.chunk,
            args.first_seed,
            args.loads_off,
            start_from=args.start_from,
        )
        summary = finish(args.env_id, args.loads_off)
        print(
            f"{args.env_id}: bound {np.round(summary['clairvoyant_cost'], 3).tolist()} (design "
            f"{np.round(summary['design_cost'], 3).tolist()}); {summary['optimisation_wall_s']:.0f} s of "
            f"optimisation in all, {time.perf_counter() - begin:.0f} s this run"
        )
    print(write_page())
    plot_convergence()


if __name__ == "__main__":
    main()
