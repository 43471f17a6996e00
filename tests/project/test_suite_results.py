"""The task suite's committed results: every baseline has a score on every task and level of the
test split, the generated pages are what results/suite.py makes from the committed episodes, and
the statistics it reports behave as stated. Nothing here re-runs the evaluation."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from results import suite
from riser_gym import protocol


@pytest.fixture(scope="module")
def data() -> dict:
    return suite.build()


def test_every_baseline_is_scored_on_every_task_on_the_held_out_seeds():
    for env_id in [suite.BASE_TASK, *(env_id for *_, env_id in suite.suite_tasks())]:
        with open(suite.OUT / env_id / "episodes.csv", newline="") as handle:
            rows = list(csv.DictReader(handle))
        by_policy: dict[str, list[int]] = {}
        for row in rows:
            by_policy.setdefault(row["policy"], []).append(int(row["seed"]))
        for name in suite.SUITE_BASELINES:
            assert sorted(by_policy.get(name, [])) == protocol.test_seeds(), (env_id, name)


def test_the_references_score_zero_and_one(data):
    for entry in data["tasks"].values():
        assert entry["methods"]["zero"]["normalized"]["mean"] == pytest.approx(0.0, abs=1e-12)
        assert abs(entry["methods"]["lqg"]["normalized"]["mean"]) == pytest.approx(1.0, rel=1e-12)


def test_the_committed_pages_are_what_the_generator_makes(data):
    assert suite.TABLE.read_text() == suite.markdown(data), (
        "results/suite.md is stale: python -m results.suite --no-evaluate"
    )
    committed = json.loads(suite.DATA.read_text())
    assert committed == json.loads(json.dumps(data)), "results/suite.json is stale"
    readme = suite.README.read_text()
    start, end = suite.README_MARKERS
    assert readme.split(start, 1)[1].split(end, 1)[0].strip() == suite.readme_table(data)
    start, end = suite.README_HEADROOM_MARKERS
    assert readme.split(start, 1)[1].split(end, 1)[0].strip() == suite.readme_headroom(data)


def test_the_headroom_table_scores_every_method_on_the_bounds_episodes(data):
    """Suite v2's headroom (issue 34): every v2 hard task and the composite are in it; on a bound's
    episodes zero control scores 0 and the design closes none of its own headroom; solved is the
    5 % rule; no committed method is below the bound; a v2 task unchanged from v1 has v1's episodes."""
    from results import bounds

    entries = data["headroom"]
    assert set(suite.v2_hard_tasks()) <= set(entries) and "RiserOffshoreHard-v2" in entries
    assert entries["RiserActuatorHard-v2"]["episodes_of"] == "RiserActuatorHard-v1"
    checked = 0
    for env_id, entry in entries.items():
        if entry is None:
            continue
        assert entry["solved"] == (entry["headroom"] < bounds.SOLVED_HEADROOM)
        methods = entry["methods"]
        if "zero" in methods:
            assert methods["zero"]["score"] == pytest.approx(0.0, abs=1e-6)  # episodes.csv: 8 digits
            assert methods["zero"]["cost"] == pytest.approx(entry["zero_cost"]["mean"], rel=1e-6)
        if entry["design"] in methods:
            assert methods[entry["design"]]["closed"] == pytest.approx(0.0, abs=1e-6)
            checked += 1
        for name, method in methods.items():
            assert method["cost"] >= entry["clairvoyant_cost"]["mean"] * (1 - 1e-6), (env_id, name)
            if method["score"] is not None:
                assert method["score"] <= 1.0 + 1e-6, (env_id, name)
    assert checked >= 2


def test_every_suite_model_in_the_manifest_is_scored(data):
    from results.manifest import load

    for name, family in load().suite.items():
        for env_id, seeds in family.envs.items():
            costs = suite.read_costs(env_id)
            for seed in seeds:
                assert f"{name}_s{seed}" in costs, (env_id, name, seed)
            table = data["tasks"][env_id]["methods"] if env_id in data["tasks"] else data["v2_hard"][env_id]
            assert name in table, (env_id, name)


def _write_episodes(task_dir, seeds, rows) -> None:
    """A task's ``episodes.csv`` of ``rows`` (``{policy: cost per seed}``), as results.suite writes it."""
    task_dir.mkdir(exist_ok=True)
    with open(task_dir / "episodes.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["policy", "seed", "score"])
        for name, costs in rows.items():
            writer.writerows([name, seed, cost] for seed, cost in zip(seeds, costs, strict=True))


def test_head_to_head_interval_separates_a_clear_winner_and_not_a_tie(tmp_path, monkeypatch):
    rng = np.random.default_rng(1)
    seeds = protocol.test_seeds()
    base = rng.uniform(50, 60, len(seeds))
    rows = {"lqg": base, "pd": base + 5.0}
    for s in range(3):
        rows[f"agent_s{s}"] = base - 10.0 + rng.normal(0.0, 0.5, len(seeds))  # clearly better
        rows[f"twin_s{s}"] = base + rng.normal(0.0, 3.0, len(seeds))  # no better than LQG
    _write_episodes(tmp_path / "T-v1", seeds, rows)
    monkeypatch.setattr(suite, "OUT", tmp_path)
    result = suite.head_to_head("T-v1")
    assert (result["learned"], result["design"]) == ("agent", "lqg")
    assert result["interval"][0] > 5.0 and result["difference"] == pytest.approx(10.0, abs=1.0)
    del rows["agent_s0"], rows["agent_s1"], rows["agent_s2"]
    _write_episodes(tmp_path / "T-v1", seeds, rows)
    tie = suite.head_to_head("T-v1")
    assert tie["learned"] == "twin" and tie["interval"][0] < 0 < tie["interval"][1]


def test_head_to_head_counts_doing_nothing_as_a_design(tmp_path, monkeypatch):
    """Where zero control is the best policy (VIV v2), a learned agent that beats only the feedback
    designs has not beaten the best design."""
    seeds = protocol.test_seeds()
    rows = {"zero": np.full(len(seeds), 1.0), "lqg": np.full(len(seeds), 3.0)}
    for s in range(3):
        rows[f"agent_s{s}"] = np.full(len(seeds), 2.0)
    _write_episodes(tmp_path / "T-v1", seeds, rows)
    monkeypatch.setattr(suite, "OUT", tmp_path)
    result = suite.head_to_head("T-v1")
    assert result["design"] == "zero" and result["difference"] == pytest.approx(-1.0)


def test_the_head_to_head_covers_every_hard_task_with_its_own_episodes(data):
    """The v1 hard tasks and suite v2's hard tasks that have episodes of their own; a v2 task that
    is its v1 twin (actuator, sensor faults) is not scored twice."""
    tasks = list(data["head_to_head"])
    assert tasks[: len(suite.hard_tasks())] == suite.hard_tasks()
    v2_own = [t for t in suite.v2_hard_tasks() if suite.episodes_task(t) == t]
    assert {"RiserVIVHard-v2", "RiserHeaveHard-v2", "RiserOffshoreHard-v2"} <= set(v2_own) <= set(tasks)
    assert "RiserActuatorHard-v2" not in tasks and "RiserSensorFaultsHard-v2" not in tasks
    for env_id in tasks:
        costs = suite.read_costs(env_id)
        h = data["head_to_head"][env_id]
        best = min((n for n in costs if n in suite.BASELINE_NAMES), key=lambda n: np.mean(list(costs[n].values())))
        assert h["design"] == best  # zero control included


def test_transfer_pairs_each_method_across_the_splits_on_the_same_seeds(tmp_path, monkeypatch):
    seeds = protocol.test_seeds()
    costs = {
        "test": {"lqg": 30.0, "agent_s0": 40.0, "agent_s1": 60.0, "only_test": 1.0},
        "train": {"lqg": 20.0, "agent_s0": 20.0, "agent_s1": 30.0},
    }
    (tmp_path / "T-v1").mkdir()
    for split, by_policy in costs.items():
        with open(tmp_path / "T-v1" / suite.EPISODE_FILES[split], "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["policy", "seed", "score"])
            for name, cost in by_policy.items():
                writer.writerows([name, seed, cost + 0.01 * (seed - seeds[0])] for seed in seeds)
    (tmp_path / "U-v1").mkdir()  # a task with no training-split episodes: not in the table
    monkeypatch.setattr(suite, "OUT", tmp_path)
    monkeypatch.setattr(suite, "suite_tasks", lambda: [("s", "hard", "T-v1"), ("s", "easy", "U-v1")])
    spread = 0.01 * (len(seeds) - 1) / 2  # the episodes' mean offset
    result = suite.transfer()
    assert list(result) == ["T-v1"] and set(result["T-v1"]) == {"lqg", "agent"}
    np.testing.assert_allclose(result["T-v1"]["lqg"], [20.0 + spread, 30.0 + spread])
    np.testing.assert_allclose(result["T-v1"]["agent"], [25.0 + spread, 50.0 + spread])
    with pytest.raises(ValueError, match="split must be one of"):
        suite.task_kwargs("T-v1", "validation")


def test_probability_of_improvement_is_rliables():
    from rliable import metrics

    rng = np.random.default_rng(3)
    x, y = rng.normal(1.0, 1.0, (20, 4)), rng.normal(0.0, 1.0, (3, 4))
    y[0, 1] = x[5, 1]  # a tie counts one half
    ties = np.round(rng.normal(0.0, 1.0, (6, 2)), 0)  # many ties
    cases = [(x, y), (y, x), (x, x), (ties, ties[::-1]), (ties, np.zeros((4, 2)))]
    for a, b in cases:
        assert suite.probability_of_improvement(a, b) == pytest.approx(
            metrics.probability_of_improvement(a, b), abs=1e-12
        )
    assert suite.probability_of_improvement(np.ones((3, 1)), np.zeros((2, 1))) == 1.0


def test_paired_comparison_of_two_policies_on_the_same_episodes():
    from results.paired import paired

    costs = suite.read_costs(suite.BASE_TASK)
    same = paired(suite.BASE_TASK, "lqg", "lqg")
    assert same["difference"] == 0.0 and same["interval"] == [0.0, 0.0] and same["first_better"] == 0
    r = paired(suite.BASE_TASK, "lqg", "zero")
    zero, lqg = np.array(list(costs["zero"].values())), np.array(list(costs["lqg"].values()))
    assert r["difference"] == pytest.approx(zero.mean() - lqg.mean(), rel=1e-12)
    assert r["interval"][0] < r["difference"] < r["interval"][1]
    assert r["first_better"] == int(np.sum(np.array([costs["zero"][e] - costs["lqg"][e] for e in costs["lqg"]]) > 0))
    with pytest.raises(ValueError, match="'nobody' is not scored"):
        paired(suite.BASE_TASK, "nobody", "lqg")


def test_a_learning_curve_counts_env_steps_and_training_hours_where_the_run_records_them(tmp_path):
    import shutil

    from agents.callbacks import WALL_CLOCK

    committed = suite.ROOT / "results" / "models" / "RiserHeaveHard-v2_suite_ppo_scratch_s0"
    shutil.copy(committed / "config.json", tmp_path / "config.json")
    repeat = json.loads((committed / "config.json").read_text())["action_repeat"]
    record = [{"timesteps": 10, "score": 3.0, WALL_CLOCK: 360.0}, {"timesteps": 20, "score": 2.0, WALL_CLOCK: 720.0}]
    (tmp_path / "evaluations.json").write_text(json.dumps(record))
    steps, cost, hours = suite._curve(tmp_path, "validation")
    assert steps.tolist() == [10 * repeat, 20 * repeat] and cost.tolist() == [3.0, 2.0]
    assert hours.tolist() == [0.1, 0.2]
    del record[0][WALL_CLOCK]  # a run from before evaluations recorded their wall clock
    (tmp_path / "evaluations.json").write_text(json.dumps(record))
    assert suite._curve(tmp_path, "validation")[2] is None


def test_the_bound_normalised_aggregates_are_rliables_over_the_v2_hard_tasks(data):
    from rliable import metrics

    every, unsolved = data["bound_aggregates"], data["bound_aggregates_unsolved"]
    assert every["tasks"] == [t for t in suite.v2_hard_tasks() if data["headroom"].get(t)]
    assert unsolved["tasks"] == [t for t in every["tasks"] if not data["headroom"][t]["solved"]]
    assert 0 < len(unsolved["tasks"]) < len(every["tasks"])
    for agg in (every, unsolved):
        for name, m in agg["methods"].items():
            entries = [data["headroom"][t] for t in agg["tasks"]]
            runs = [e["methods"][e["design"] if name == suite.BEST_DESIGN else name]["run_scores"] for e in entries]
            matrix = np.array(runs).T  # (runs, tasks)
            assert m["iqm"][0] == pytest.approx(metrics.aggregate_iqm(matrix), rel=1e-12)
            assert m["mean"][0] == pytest.approx(matrix.mean(), rel=1e-12)
            assert m["iqm"][1] <= m["iqm"][0] + 1e-9 and m["iqm"][0] <= m["iqm"][2] + 1e-9
    # each run's score is the task's references applied to its cost: zero control's runs average 0,
    # to the committed costs' 8 significant digits (float32, relative 6e-8) over the smallest span
    # J_zero - J_clair (VIV v2's, 0.017 of J_zero): at most 4e-6, so 1e-4 is a margin, not a fit
    for t in every["tasks"]:
        assert np.mean(data["headroom"][t]["methods"]["zero"]["run_scores"]) == pytest.approx(0.0, abs=1e-4)
    assert suite.BEST_DESIGN in every["methods"] and "zero" in every["methods"]


def test_a_plateau_is_a_doubling_that_gains_less_than_the_rule():
    """The budgets table's rule (issue 33): a doubling of the budget that lowers the selected
    validation cost by less than 2 % is the plateau; a wider step is not a doubling."""
    steps = suite.ladder_steps({4_000_000: 37.6, 1_000_000: 40.0, 2_000_000: 38.0, 16_000_000: 30.0})
    assert [s["env_steps"] for s in steps] == [1_000_000, 2_000_000, 4_000_000, 16_000_000]
    assert steps[0]["change"] is None and not steps[0]["doubling"]
    assert steps[1]["change"] == pytest.approx(-0.05) and steps[1]["doubling"] and not steps[1]["plateau"]
    assert steps[2]["change"] == pytest.approx(37.6 / 38.0 - 1) and steps[2]["plateau"]  # -1.05 %
    assert not steps[3]["doubling"] and not steps[3]["plateau"]  # 4M -> 16M: not one doubling
    assert suite.ladder_steps({1_000_000: 10.0, 2_000_000: 10.5})[1]["plateau"]  # worse is a plateau too
    assert not suite.ladder_steps({1_000_000: 10.0, 2_000_000: 9.7})[1]["plateau"]  # -3 %


def test_the_budgets_table_gathers_each_family_across_its_budgets(data):
    """Every suite family that selects on validation is in the budgets table under its id without
    the budget, at the budget its runs trained for, with its seeds' mean selected validation cost."""
    from agents.run import RunConfig
    from results.manifest import load

    ladders = data["ladders"]
    for family in load().suite.values():
        if family.curves != "validation":
            continue
        chain = suite._BUDGET_SUFFIX.sub("", family.id)
        for env_id in family.envs:
            dirs = family.model_dirs(env_id)
            config = RunConfig.load(dirs[0])
            budget = config.timesteps * config.action_repeat  # independent of RunConfig.env_steps
            step = next(s for s in ladders[env_id][chain]["budgets"] if s["env_steps"] == budget)
            records = [json.loads((d / "evaluations.json").read_text()) for d in dirs]
            expected = np.mean([min(r["score"] for r in record) for record in records])
            assert step["cost"] == pytest.approx(expected, rel=1e-12)
            starts = sum(min(record, key=lambda r: r["score"])["timesteps"] == 0 for record in records)
            assert ladders[env_id][chain]["untrained"][budget] == starts
    assert [s["env_steps"] for s in ladders["RiserActuatorHard-v1"]["suite_ppo_scratch"]["budgets"]] == [
        1_000_000,
        4_000_000,
        8_000_000,
    ]


def test_the_plateau_rule_runs_on_the_two_strongest_methods_that_learned():
    """The two methods the plateau rule runs on are the cheapest at 1M among the suite's own
    settings that learned: an ablation (a task-tuned recipe) and a residual that kept its base at
    every seed are passed over, and a method without a 1M run is not ranked."""

    def chain(cost, current=True, untrained=0, budget=1_000_000):
        return {
            "budgets": [{"env_steps": budget, "cost": cost}],
            "seeds": {budget: 3},
            "untrained": {budget: untrained},
            "current": {budget: current},
        }

    chains = {
        "residual": chain(20.0, untrained=3),
        "tuned": chain(30.0, current=False),
        "crossq": chain(31.0),
        "history": chain(10.0, budget=4_000_000),
        "ppo": chain(50.0),
        "sac": chain(60.0),
        "residual_partly": chain(40.0, untrained=2),
    }
    assert suite.strongest_at_1m(chains) == ["crossq", "residual_partly"]
    assert suite.strongest_at_1m(chains, n=3) == ["crossq", "residual_partly", "ppo"]


def test_a_residual_that_kept_its_base_is_not_the_best_learned(data):
    """A residual family whose every seed selected its untrained start (its base law) is the
    design, not a learned policy: the head-to-head and the headroom table pass it over."""
    family, env_id = "suite_ppo_residual_lqg_actuator", "RiserActuatorHard-v1"
    assert suite.keeps_its_base(family, env_id) and suite.keeps_its_base(family, "RiserActuatorHard-v2")
    assert not suite.keeps_its_base("suite_ppo_scratch_8m", env_id)
    assert not suite.keeps_its_base("lqg_actuator", env_id)  # a baseline, not a family
    costs = suite.method_runs(suite.read_costs(env_id))
    assert costs[family].mean() < data["head_to_head"][env_id]["learned_cost"]  # the cheapest, and passed over
    assert data["head_to_head"][env_id]["learned"] != family
    assert not data["headroom"]["RiserActuatorHard-v2"]["methods"][family]["learned"]
