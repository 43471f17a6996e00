"""The committed results: the README's headline table is generated from results/headline.json."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import gymnasium as gym
import pytest

import riser_gym  # noqa: F401  (registers the ids)

ROOT = Path(__file__).resolve().parents[1]


def _aggregate():
    spec = importlib.util.spec_from_file_location("aggregate", ROOT / "results" / "aggregate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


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


def test_interval_of_identical_samples_is_exactly_zero():
    aggregate = _aggregate()
    mean, half = aggregate.interval([235.91564, 235.91564, 235.91564])
    assert half == 0.0 and mean == pytest.approx(235.91564)
    assert aggregate.interval([1.0, 2.0, 3.0])[1] == pytest.approx(4.303 * 1.0 / 3**0.5)
