"""The committed results: the README's headline table is generated from results/headline.json."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)

ROOT = Path(__file__).resolve().parents[2]


def _script(name: str):
    """A script of results/ as a module."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "results" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _aggregate():
    return _script("aggregate")


def test_readme_headline_table_is_generated_from_headline_json():
    aggregate = _aggregate()
    headline = json.loads((ROOT / "results" / "headline.json").read_text())
    readme = (ROOT / "README.md").read_text()
    start, end = aggregate.README_MARKERS
    table = readme.split(start, 1)[1].split(end, 1)[0].strip()
    assert table == aggregate.readme_table(headline)


def test_headline_is_on_registered_tasks_and_marks_diverged_episodes():
    headline = json.loads((ROOT / "results" / "headline.json").read_text())
    for env_id, policies in headline.items():
        gym.spec(env_id)  # a registered (current) task id
        assert "adaptive" in policies
        for name, entry in policies.items():
            assert 0 <= entry["diverged"] <= entry["episodes"], name
    aggregate = _aggregate()
    cell = aggregate._cell({"score": [2e4, 1.0], "relative": [99.0, 1.0], "diverged": 3, "episodes": 60}, False)
    assert "3/60 diverged" in cell
    clean = {"score": [50.0, 0.0], "relative": [-0.7, 0.0], "diverged": 0, "episodes": 20}
    assert "diverged" not in aggregate._cell(clean, False)


def test_aggregate_pairs_each_policy_with_the_reference_on_the_same_episodes(tmp_path):
    aggregate = _aggregate()
    rows = ["policy,seed,score,chattering,diverged"]
    for seed, (pd, adaptive) in zip((20000, 20001), ((50.0, 100.0), (20.0, 80.0)), strict=True):
        rows += [f"pd,{seed},{pd},0,0", f"adaptive,{seed},{adaptive},0,0"]
        rows += [f"agent_s0,{seed},{0.9 * pd},0,0", f"agent_s1,{seed},{1.1 * pd},0,0"]
    (tmp_path / "episodes.csv").write_text("\n".join(rows) + "\n")
    versus_pd = aggregate.aggregate(tmp_path, "pd")
    assert versus_pd["agent"]["samples"] == "training seeds"
    assert versus_pd["agent"]["relative"][0] == pytest.approx(0.0)  # -10 % and +10 % per seed
    assert versus_pd["agent"]["per_seed_relative"] == pytest.approx({0: -0.1, 1: 0.1})
    versus_adaptive = aggregate.aggregate(tmp_path)
    assert versus_adaptive["pd"]["relative"][0] == pytest.approx((-0.5 - 0.75) / 2)


def test_interval_of_identical_samples_is_exactly_zero():
    aggregate = _aggregate()
    mean, half = aggregate.interval([235.91564, 235.91564, 235.91564])
    assert half == 0.0 and mean == pytest.approx(235.91564)
    assert aggregate.interval([1.0, 2.0, 3.0])[1] == pytest.approx(4.303 * 1.0 / 3**0.5)


def _learning_curves():
    return _script("learning_curves")


def test_interquartile_mean_and_its_bootstrap_interval():
    curves = _learning_curves()
    assert curves.iqm([1.0, 2.0, 3.0, 4.0, 100.0]) == pytest.approx(3.0)  # the outlier is dropped
    assert curves.iqm([5.0, 1.0, 3.0, 7.0]) == pytest.approx(4.0)  # the middle two of four
    values = np.random.default_rng(0).normal(10.0, 1.0, 40)
    low, high = curves.bootstrap_interval(values)
    assert low < curves.iqm(values) < high and high - low < 1.5


def test_learning_curves_group_seeds_and_count_env_steps_with_action_repeat(tmp_path):
    curves = _learning_curves()
    for seed, repeat in ((0, 10), (1, 10)):
        run = tmp_path / f"ppo_x_s{seed}"
        run.mkdir()
        (run / "config.json").write_text(json.dumps({"env": "RiserVessel3D-v1", "action_repeat": repeat}))
        history = [{"timesteps": t, "score": 100.0 + seed} for t in (100, 200)]
        (run / "evaluations.json").write_text(json.dumps(history))
    groups = curves.read_runs(sorted(tmp_path.iterdir()))
    assert list(groups) == ["ppo_x"] and len(groups["ppo_x"]) == 2
    np.testing.assert_array_equal(groups["ppo_x"][0]["steps"], [1000, 2000])
