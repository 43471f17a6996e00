"""The committed results: every generated page is what results/aggregate.py makes from the
committed held-out evaluations (results/<task>/episodes.csv) and the manifest
(results/experiments.yaml), every committed model is the manifest's, and every number the
READMEs quote is the tables'. Nothing here re-runs the 12-minute evaluation."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)
from agents.run import RunConfig
from baselines.registry import TASK_BASELINES
from results import aggregate, learning_curves, reproduce
from results.manifest import MODELS, RESULTS, ROOT, Experiment, Manifest, load

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


@pytest.fixture(scope="module")
def manifest() -> Manifest:
    return load()


@pytest.fixture(scope="module")
def benchmark() -> dict:
    return json.loads((RESULTS / "benchmark.json").read_text())


def test_every_committed_model_is_one_manifest_entrys(manifest):
    committed = {d.name for d in MODELS.iterdir() if d.is_dir()}
    listed = [Path(d).name for task in manifest.tasks.values() for d in manifest.model_dirs(task)]
    listed += [d.name for family in manifest.suite.values() for env in family.envs for d in family.model_dirs(env)]
    assert len(listed) == len(set(listed))  # no model in two families
    assert set(listed) == committed
    for name in committed:
        experiment, env_id, seed = manifest.locate(name)
        assert seed in experiment.envs[env_id]
        if experiment.id not in manifest.suite:  # the suite's are scored by results/suite.py
            gym.spec(aggregate._task(env_id, manifest))  # scored on a registered (current) task
        assert experiment.study is None or (RESULTS / experiment.study).exists(), experiment.id


def test_the_manifest_rejects_what_it_cannot_mean(tmp_path, manifest):
    text = (RESULTS / "experiments.yaml").read_text()
    bad = tmp_path / "experiments.yaml"
    bad.write_text(text.replace("status: ablation", "status: abandoned", 1))
    with pytest.raises(ValueError, match="status must be one of"):
        load(bad)
    bad.write_text(text.replace("  sgn: {headline: false}\n", ""))
    with pytest.raises(ValueError, match="registry's"):
        load(bad)
    with pytest.raises(KeyError, match="no model"):
        manifest.locate("RiserVessel3D-v1_nosuch_s0")
    assert list(manifest.baselines) == list(TASK_BASELINES)


def test_reproduce_without_evaluating_rebuilds_the_committed_tables_byte_for_byte(manifest, benchmark):
    """What ``python -m results.reproduce --no-evaluate`` writes (``results.aggregate.main``: the rows
    from the committed CSVs with every bootstrap, then the pages from the rows), without writing
    anything: byte-equal to the committed benchmark.json, benchmark.md, legacy.md and the READMEs."""
    fresh = aggregate.aggregate(manifest)
    text = aggregate.benchmark_json(fresh)
    rows = json.loads(text)
    assert list(rows) == list(benchmark) == list(manifest.tasks.values())
    for task in rows:
        assert list(rows[task]) == list(benchmark[task])
        for name, entry in rows[task].items():
            assert entry == benchmark[task][name], (task, name)
    assert text == aggregate.BENCHMARK_JSON.read_text()
    for path, page in aggregate.render(rows, manifest).items():
        assert page == path.read_text(), f"{path.relative_to(ROOT)} is not what reproduce --no-evaluate writes"


@pytest.mark.parametrize("task, row", [("RiserVessel3DRandom-v1", "ppo_scratch"), ("RiserVessel3DRandom-v1", "pd")])
def test_benchmark_json_iqm_intervals_are_the_bootstraps(manifest, benchmark, task, row):
    import csv

    from agents.reporting import iqm_interval

    rows = list(csv.DictReader(open(RESULTS / task / "episodes.csv")))
    reference = {r["seed"]: float(r["score"]) for r in rows if r["policy"] == manifest.reference}
    if row in manifest.baselines:  # one sample per episode
        samples = [float(r["score"]) / reference[r["seed"]] for r in rows if r["policy"] == row]
    else:  # one per training seed: its mean over the episodes
        experiment = manifest.experiments[row]
        env_id = experiment.env_for(task)
        samples = [
            np.mean(
                [
                    float(r["score"]) / reference[r["seed"]]
                    for r in rows
                    if r["policy"] == experiment.run_name(env_id, s)
                ]
            )
            for s in experiment.envs[env_id]
        ]
    assert len(samples) in (5, 20)
    assert benchmark[task][row]["iqm_normalized"] == pytest.approx(list(iqm_interval(samples)), rel=1e-12)


def test_every_generated_page_is_what_the_generator_makes(manifest, benchmark):
    for path, text in aggregate.render(benchmark, manifest).items():
        assert path.read_text() == text, f"{path.relative_to(ROOT)} is stale: run python -m results.aggregate"
    assert [d["iqm"] for d in aggregate.figure_data(benchmark, manifest)]  # the figure has data


def test_the_readme_headline_is_at_most_twelve_rows_of_baselines_and_current_recipes(manifest, benchmark):
    readme = (ROOT / "README.md").read_text()
    start, end = aggregate.README_MARKERS
    table = readme.split(start, 1)[1].split(end, 1)[0].strip()
    assert table == aggregate.readme_table(benchmark, manifest)
    rows = table.splitlines()[2:]
    assert 4 < len(rows) <= aggregate.HEADLINE_ROWS
    for _, cells in aggregate.headline_rows(manifest):
        for task, name in cells.items():
            if name in manifest.experiments:
                env_id = manifest.experiments[name].env_for(task)
                assert manifest.experiments[name].status[env_id] == "current", name


def test_quoted_numbers_are_the_tables_and_no_interval_is_quoted_by_hand(manifest, benchmark):
    quoted = 0
    for page in aggregate.PAGES_WITH_QUOTES:
        text = page.read_text()
        if page.parent == ROOT:  # the top README: its headline section only
            text = text.split("<!-- section:headline -->", 1)[1].split("<!-- /section:headline -->", 1)[0]
            start, end = aggregate.README_MARKERS
            text = text.split(start, 1)[0] + text.split(end, 1)[1]
        for task, row, what, value in aggregate.QUOTE.findall(text):
            quoted += 1
            assert value == aggregate.quote(benchmark, manifest, task, row, what), (page.name, task, row, what)
        bare = aggregate.QUOTE.sub("", text)
        assert not re.findall(r"\d\s?% ± \d", bare), f"{page.name} quotes an interval by hand: quote it from the tables"
    assert quoted >= 10


def test_a_stale_quote_is_rewritten():
    entry = {"score": [26.05, 1.1], "relative": [-0.74, 0.01], "relative_to_pd": [-0.144, 0.036]}
    benchmark = {"T-v1": {"x": {**entry, "kind": "experiment", "seeds": [0, 1], "diverged": 0, "episodes": 40}}}
    manifest = Manifest({"random": "T-v1"}, 20, 20000, "adaptive", (), {})
    text = "at <!--q random x vs_pd-->-99.0%<!----> and <!--q random x seeds-->3 seeds<!---->"
    out = aggregate.with_quotes(text, benchmark, manifest)
    assert out == "at <!--q random x vs_pd-->-14.4% ± 3.6%<!----> and <!--q random x seeds-->2 seeds<!---->"
    with pytest.raises(ValueError, match="quote field"):
        aggregate.quote(benchmark, manifest, "random", "x", "nosuch")


def test_cells_mark_diverged_episodes_and_single_seeds():
    crashed = {"kind": "experiment", "score": [2e4, 1.0], "relative": [99.0, 1.0], "diverged": 3, "episodes": 60}
    assert "3/60 diverged" in aggregate._cell({**crashed, "seeds": [0, 1, 2]}, False)
    clean = {"kind": "baseline", "score": [50.0, 0.0], "relative": [-0.7, 0.0], "diverged": 0, "episodes": 20}
    assert aggregate._cell(clean, False) == "50 (-70%)"  # identical episodes: no interval
    one = {"kind": "experiment", "score": [45.9, math.nan], "relative": [-0.52, math.nan], "diverged": 0}
    assert aggregate._cell({**one, "episodes": 20, "seeds": [0]}, False) == "45.9 (-52%, 1 seed)"


def test_aggregate_pairs_each_row_with_the_reference_on_the_same_episodes(tmp_path, monkeypatch):
    monkeypatch.setattr(aggregate, "iqm_interval", lambda samples: (float(np.mean(samples)), 0.0, 0.0))
    task = tmp_path / "T-v1"
    task.mkdir()
    rows = ["policy,seed,score,chattering,diverged"]
    for seed, (pd, adaptive) in zip((20000, 20001), ((50.0, 100.0), (20.0, 80.0)), strict=True):
        rows += [f"pd,{seed},{pd},0,0", f"adaptive,{seed},{adaptive},0,0"]
        rows += [f"T-v1_agent_s0,{seed},{0.9 * pd},0,0", f"T-v1_agent_s1,{seed},{1.1 * pd},0,1"]
    (task / "episodes.csv").write_text("\n".join(rows) + "\n")
    for seed in (0, 1):
        (tmp_path / f"T-v1_agent_s{seed}").mkdir()
        config = RunConfig(residual=False, timesteps=200_000, action_repeat=10, seed=seed).to_dict()
        (tmp_path / f"T-v1_agent_s{seed}" / "config.json").write_text(json.dumps(config))
    agent = Experiment("agent", "an agent", "PPO", {"T-v1": (0, 1)}, {"T-v1": "current"}, {"T-v1": "x"})
    manifest = Manifest({"t": "T-v1"}, 2, 20000, "adaptive", (), {"pd": True, "adaptive": True}, {"agent": agent})
    out = aggregate.evaluate_rows(task, manifest, models=tmp_path)
    assert list(out) == ["pd", "adaptive", "agent"]
    assert out["agent"]["samples"] == "training seeds" and out["agent"]["seeds"] == [0, 1]
    assert out["agent"]["relative_to_pd"][0] == pytest.approx(0.0)  # -10 % and +10 % per seed
    assert out["agent"]["per_seed_relative"] == pytest.approx({"0": 0.9 * 0.375 - 1, "1": 1.1 * 0.375 - 1})
    assert out["pd"]["relative"][0] == pytest.approx((-0.5 - 0.75) / 2)  # over the episodes
    assert out["agent"]["diverged"] == 2 and out["agent"]["budget"] == "2M env steps"


def test_reproduce_evaluates_every_baseline_and_listed_model_on_each_task(manifest):
    commands = reproduce.evaluate_commands(manifest)
    assert len(commands) == len(manifest.tasks)
    for command, task in zip(commands, manifest.tasks.values(), strict=True):
        assert command[command.index("--env") + 1] == task
        policies = command[command.index("--policies") + 1 : command.index("--episodes")]
        assert policies == [*TASK_BASELINES, *manifest.model_dirs(task)]
        traced = command[command.index("--trace") + 1 : command.index("--out")]
        assert set(traced) <= set(policies)
    assert (
        reproduce.train_commands(manifest, "ppo_scratch")[0]
        == "bash results/train.sh ppo_scratch RiserVessel3D-v1 0 1 2 3 4"
    )


def test_every_link_of_the_results_pages_resolves():
    pages = [RESULTS / "benchmark.md", RESULTS / "legacy.md", *sorted((RESULTS / "studies").rglob("*.md"))]
    broken = []
    for page in pages:
        for target in LINK.findall(page.read_text()):
            if re.match(r"^[a-z]+://|^#", target):
                continue
            if not (page.parent / target.split("#", 1)[0]).exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert not broken, broken


def test_learning_curves_group_seeds_and_count_env_steps_with_action_repeat(tmp_path):
    for seed, repeat in ((0, 10), (1, 10)):
        run = tmp_path / f"ppo_x_s{seed}"
        run.mkdir()
        (run / "config.json").write_text(json.dumps({"env": "RiserVessel3D-v1", "action_repeat": repeat}))
        history = [{"timesteps": t, "score": 100.0 + seed} for t in (100, 200)]
        (run / "evaluations.json").write_text(json.dumps(history))
    groups = learning_curves.read_runs(sorted(tmp_path.iterdir()))
    assert list(groups) == ["ppo_x"] and len(groups["ppo_x"]) == 2
    np.testing.assert_array_equal(groups["ppo_x"][0]["steps"], [1000, 2000])


def test_every_family_with_curves_has_them(manifest):
    for experiment in manifest.experiments.values():
        if experiment.curves == "validation":
            for env_id in experiment.envs:
                assert (RESULTS / "curves" / f"{env_id}_{experiment.id}.png").exists(), (env_id, experiment.id)


def test_each_apg_familys_command_is_what_its_models_record(manifest):
    """The manifest's APG commands against the settings each model saved (``apg.json``)."""
    import shlex

    flags = {"--iterations": "iterations", "--window": "window", "--residual-alpha": "residual_alpha"}
    flags |= {"--rate-penalty": "rate_penalty", "--base": "base"}
    defaults = {"window": 50, "rate_penalty": 1.0, "base": "adaptive"}
    checked = 0
    for experiment in manifest.experiments.values():
        for env_id, seeds in experiment.envs.items():
            command = experiment.train[env_id]
            if "agents.apg" not in command:
                continue
            for seed in seeds:
                words = shlex.split(command.format(env=env_id, seed=seed))
                pairs = zip(words, words[1:], strict=False)
                given = {flags[w]: type(defaults.get(flags[w], 0.0))(v) for w, v in pairs if w in flags}
                saved = json.loads((MODELS / experiment.run_name(env_id, seed) / "apg.json").read_text())
                for key in flags.values():
                    expected = saved.get(key, defaults.get(key))
                    assert given.get(key, defaults.get(key)) == expected, (experiment.id, seed, key)
                assert saved["seed"] == seed and saved["env"] == env_id
                checked += 1
    assert checked == 21
