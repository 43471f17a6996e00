"""The clairvoyant bound (:mod:`results.bounds`): its plans replay in the env to their cost, it is
below every committed policy's episode cost, and on the load-free nominal task it is the LQ optimum."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from results import bounds

RESULTS = Path(bounds.__file__).resolve().parent
SUMMARIES = sorted(bounds.BOUNDS_DIR.glob("*.json"))


def _summary(path: Path) -> dict:
    return json.loads(path.read_text())


def test_the_nominal_bounds_are_committed():
    names = {path.stem for path in SUMMARIES}
    assert {"RiserVessel3D-v1", "RiserVessel3D-v1_loads_off"} <= names
    for path in SUMMARIES:
        assert path.with_suffix(".npz").exists(), f"{path.name} has no plans"


@pytest.mark.parametrize("path", SUMMARIES, ids=lambda p: p.stem)
def test_replaying_a_committed_plan_in_the_env_reproduces_its_bound(path):
    summary = _summary(path)
    state = bounds._read_state(path.with_suffix(".npz"))
    assert state["seeds"].tolist() == summary["seeds"]
    # the first episode (a whole episode in the env, open loop, from its seed)
    cost, crashed = bounds.replay(summary["env"], summary["seeds"][0], state["actions"][0], summary["env_kwargs"])
    assert not crashed
    assert cost == pytest.approx(summary["clairvoyant_cost"][0], rel=1e-9)
    # the torch model the search ran on is the env's cost (float32 actions in the env)
    np.testing.assert_allclose(summary["clairvoyant_cost"], state["best_cost"], rtol=1e-6)
    # the search never ends above its start, and the convergence is recorded
    assert np.all(np.asarray(summary["clairvoyant_cost"]) <= np.asarray(summary["design_cost"]) * (1 + 1e-6))
    assert state["history"].shape[1] == len(summary["seeds"]) and len(state["history"]) == summary["evaluations"]
    assert np.all(state["history"].min(axis=0) == state["best_cost"])


def _committed_episodes(env_id: str) -> list[dict]:
    """Every committed test-split episode cost of ``env_id`` (the suite's and the base tasks' CSVs;
    a v2 task unchanged from v1 has v1's episodes, :func:`results.suite.episodes_task`)."""
    from results.suite import episodes_task

    rows = []
    for path in (RESULTS / "suite" / episodes_task(env_id) / "episodes.csv", RESULTS / env_id / "episodes.csv"):
        if path.exists():
            with path.open() as handle:
                rows += [
                    {"policy": r["policy"], "seed": int(r["seed"]), "score": float(r["score"])}
                    for r in csv.DictReader(handle)
                ]
    return rows


@pytest.mark.parametrize("path", [p for p in SUMMARIES if not _summary(p)["env_kwargs"]], ids=lambda p: p.stem)
def test_the_bound_is_at_or_below_every_committed_policy_episode(path):
    summary = _summary(path)
    env = gym.make(summary["env"], **bounds.task_kwargs(summary["env"]))
    deterministic = not env.unwrapped.task.config.random_draws  # then every seed is the same episode
    env.close()
    bound = dict(zip(summary["seeds"], summary["clairvoyant_cost"], strict=True))
    rows = _committed_episodes(summary["env"])
    compared = 0
    for row in rows:
        if deterministic or row["seed"] in bound:
            reference = bound[summary["seeds"][0]] if deterministic else bound[row["seed"]]
            assert row["score"] >= reference * (1 - 1e-6), f"{row['policy']} seed {row['seed']} scores below the bound"
            compared += 1
    assert compared >= len(bound)  # at least the design's own episodes are committed


def test_on_the_load_free_nominal_task_the_bound_is_the_lq_optimum(tmp_path):
    """A short horizon (30 periods) of the validation in results/bounds.md: without loads, from
    the known start, the open-loop optimum is the LQ optimum (the force limits are not reached)."""
    from baselines.lqg import LQGController, lq_optimal_cost

    horizon, quiet = 30, lambda *_: None
    first = bounds.optimise("RiserVessel3D-v1", 1, 4, 2, loads_off=True, out=tmp_path, horizon=horizon, log=quiet)
    assert int(first["iterations"]) == 4 and len(first["chunk_ends"]) == 2
    # the same command continues the search from its state (a killed run loses one chunk at most)
    state = bounds.optimise("RiserVessel3D-v1", 1, 64, 60, loads_off=True, out=tmp_path, horizon=horizon, log=quiet)
    assert int(state["iterations"]) >= 64 and np.array_equal(
        state["history"][: len(first["history"])], first["history"]
    )
    optimum = lq_optimal_cost(LQGController().axes, np.tile(np.linspace(0.0, 10.0, 101), (3, 1)), horizon)
    assert state["design_cost"][0] > 1.05 * optimum  # LQG's first 30 periods are far from it: the search works
    assert state["best_cost"][0] == pytest.approx(optimum, rel=1e-2)
    assert np.abs(state["actions"]).max() < 1.0  # inside the force limits, where the LQ optimum applies
    cost, crashed = bounds.replay("RiserVessel3D-v1", 20_000, state["actions"][0], bounds.LOADS_OFF)
    assert not crashed and cost == pytest.approx(state["best_cost"][0], rel=1e-6)


def test_a_run_of_other_settings_is_refused(tmp_path):
    quiet = lambda *_: None  # noqa: E731
    bounds.optimise("RiserVessel3D-v1", 1, 0, 5, loads_off=True, out=tmp_path, horizon=5, log=quiet)
    with pytest.raises(ValueError, match="was written with"):
        bounds.optimise("RiserVessel3D-v1", 1, 0, 5, loads_off=True, out=tmp_path, horizon=6, log=quiet)
