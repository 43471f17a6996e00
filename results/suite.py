"""The task suite's table and figure: every baseline (and every suite model of the manifest) on
the test split of every scenario and level, normalised and aggregated with rliable.

    python -m results.suite                 # evaluate, then suite.md / suite.json / suite.png (~15 min, 2 cores)
    python -m results.suite --no-evaluate   # the tables and figure from the committed episodes.csv (seconds)
    python -m results.suite --only RiserVIVHard-v1   # evaluate one task (then rebuild everything)
    python -m results.suite --split train   # the hard tasks on the training split's conditions (transfer)

Protocol (:mod:`riser_gym.protocol`): each task's held-out episodes are the test seeds
``TEST_SEED ..`` on the scenario's test split (``split="test"``: conditions training never
draws). A method's cost ``J`` on a task becomes the normalised score ``(J_zero - J) / (J_zero -
J_LQG)`` (0 = zero control, 1 = LQG designed on the nominal linear model), with both references'
means over the same episodes. A baseline's runs are its episodes; a trained method's runs are its
training seeds (each seed's mean over the episodes). Aggregates over tasks: the interquartile mean
with a 95 % stratified-bootstrap interval, performance profiles, and the probability of
improvement over LQG (Agarwal et al. 2021, computed by rliable; the probability of improvement
with :func:`probability_of_improvement`, rliable's statistic vectorised). The base random task
``RiserVessel3DRandom-v1`` is scored beside the suite, as every design's nominal score.

The transfer table scores the same held-out seeds under the training split's conditions, so its
ratio is the change of conditions alone. Writes ``results/suite/<task>/episodes.csv`` (one row
per policy and episode; ``train_split_episodes.csv`` for the training split), and
``results/suite.md``, ``results/suite.json`` and ``results/suite.png``.
"""

from __future__ import annotations

import argparse
import csv
import fcntl
import functools
import json
import math
import os
import re
from pathlib import Path

import numpy as np

from baselines.registry import BASELINE_NAMES, BASELINES, scenario_baselines
from riser_gym import protocol, scenarios
from riser_gym.registration import SUITE_BASE_ID

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "results" / "suite"
TABLE, DATA, FIGURE = (ROOT / "results" / f"suite.{ext}" for ext in ("md", "json", "png"))
CURVES = ROOT / "results" / "suite_curves.png"
README = ROOT / "README.md"
#: The README's suite table sits between these (written by :func:`main`, checked by the tests).
README_MARKERS = ("<!-- suite:table -->", "<!-- /suite:table -->")
#: And its summary of suite v2's headroom (:func:`readme_headroom`).
README_HEADROOM_MARKERS = ("<!-- suite:headroom -->", "<!-- /suite:headroom -->")
#: The base task every design's nominal score is measured on.
BASE_TASK = SUITE_BASE_ID
#: The model-based baselines scored on every task (names of ``baselines/registry.py``); each
#: scenario's task also scores the designs that know its model (:func:`task_baselines`).
SUITE_BASELINES = ("zero", "pd", "adaptive", "adaptive_kf", "lqg")


def task_baselines(env_id: str) -> tuple[str, ...]:
    """The baselines scored on ``env_id``: :data:`SUITE_BASELINES` and its scenario's designs; on
    the base task every scenario's designs (each one's nominal score: LQG's where the design
    is LQG with its scenario off, its own where it knows more, as ``lqg_heave`` the tension)."""
    from riser_gym.registration import suite_env_ids

    if env_id == BASE_TASK:
        return SUITE_BASELINES + tuple(n for s in scenarios.SCENARIOS for n in scenario_baselines(s))
    scenario = suite_env_ids().get(env_id, {}).get("scenario")
    if scenario == "offshore":  # every scenario at once: every scenario's designs, and the composed one
        return SUITE_BASELINES + tuple(n for s in scenarios.SCENARIOS_V2 for n in scenario_baselines(s))
    return SUITE_BASELINES + (scenario_baselines(scenario) if scenario else ())


#: Thresholds of the performance profiles (normalised score).
TAUS = np.linspace(-0.5, 1.5, 41)


def suite_tasks(version: int = 1) -> list[tuple[str, str, str]]:
    """``(scenario, level, env id)`` of every task of the suite's ``version``, in table order."""
    return [(s, level, env_id) for s, levels in scenarios.suite(version).items() for level, env_id in levels.items()]


#: Each split's episodes file in ``results/suite/<task>/``: the test split's (every table), and
#: the training split's on the same held-out seeds (the transfer table, hard tasks).
EPISODE_FILES = {"test": "episodes.csv", "train": "train_split_episodes.csv"}


def hard_tasks(tasks=None) -> list[str]:
    """The env ids of the hard level of ``tasks`` (default :func:`suite_tasks`), in table order."""
    return [env_id for _, level, env_id in (tasks or suite_tasks()) if level == "hard"]


def v2_hard_tasks() -> list[str]:
    """The hard level of every suite-v2 family (the composite ``offshore`` included), in table order:
    scored beside the v1 table with their clairvoyant bounds (:func:`headroom_entries`)."""
    return [levels["hard"] for levels in scenarios.suite(2).values()]


def head_to_head_tasks(tasks=None) -> list[str]:
    """The tasks of the head-to-head (:func:`head_to_head`): the v1 suite's hard level, then each
    suite-v2 hard task with episodes of its own (a v2 task that is its v1 twin, seed by seed, is
    scored once, under its v1 id: :func:`episodes_task`)."""
    hard = hard_tasks(tasks)
    return hard + [env_id for env_id in v2_hard_tasks() if episodes_task(env_id) == env_id and env_id not in hard]


def episodes_task(env_id: str) -> str:
    """The task whose committed episodes are ``env_id``'s: its earlier version where the settings are
    unchanged (:func:`riser_gym.scenarios.earlier_twin`: the same episodes seed by seed), else itself."""
    from riser_gym.registration import suite_env_ids

    kwargs = suite_env_ids().get(env_id, {})
    if kwargs.get("suite_version", 1) == 1 or "scenario" not in kwargs:
        return env_id
    return scenarios.earlier_twin(kwargs["scenario"], kwargs["level"], kwargs["suite_version"]) or env_id


#: The tasks of the headroom table (:func:`headroom_entries`): the base tasks and suite v2's hard ones.
HEADROOM_TASKS = ("RiserVessel3D-v1", BASE_TASK)


def headroom_entries() -> dict[str, dict | None]:
    """Per task of :data:`HEADROOM_TASKS` and :func:`v2_hard_tasks` with a committed bound
    (``results/bounds/<task>.json``; ``None`` where it has none yet), on the bound's episodes:
    zero control's, the best design's, the full-information and the clairvoyant cost (each mean
    with its 95 % interval over the episodes), the headroom and whether the task is solved
    (:func:`results.bounds.headroom`), and every committed method's mean cost on those episodes with
    its bound-normalised score and the share of the design's headroom it closes,
    ``(J_design - J) / (J_design - J_clair)`` (above 0: better than the design)."""
    from agents.reporting import summarize
    from results import bounds

    out: dict[str, dict | None] = {}
    for env_id in [*HEADROOM_TASKS, *v2_hard_tasks()]:
        path = bounds.BOUNDS_DIR / f"{env_id}.json"
        if not path.is_file():
            out[env_id] = None
            continue
        summary = json.loads(path.read_text())
        h = bounds.headroom(summary)
        seeds = summary["seeds"]
        entry = {
            "seeds": seeds,
            "episodes_of": episodes_task(env_id),
            "design": summary["design"],
            "full_information": summary["full_information"],
            **{key: summarize(summary[key]) for key in ("zero_cost", "design_cost", "full_information_cost")},
            "clairvoyant_cost": summarize(summary["clairvoyant_cost"]),
            **{key: h[key] for key in ("headroom", "solved", "estimation", "preview")},
            # the headroom's 95 % half-width: the paired per-episode differences J_design - J_clair
            "headroom_ci95": summarize(np.subtract(summary["design_cost"], summary["clairvoyant_cost"]))["ci95"]
            / h["design"],
            "methods": {},
        }
        committed = OUT / entry["episodes_of"] / EPISODE_FILES["test"]
        if env_id not in (BASE_TASK, "RiserVessel3D-v1") and committed.is_file():
            costs = {
                name: {seed: by_seed[seed] for seed in seeds}
                for name, by_seed in read_costs(env_id).items()
                if set(seeds) <= set(by_seed)
            }
            span = h["design"] - h["clairvoyant"]
            for name, runs in method_runs(costs).items():
                cost = float(runs.mean())
                score = (
                    None
                    if h.get("design_score") is None
                    else float(protocol.bound_normalized_score(cost, h["zero"], h["clairvoyant"]))
                )
                entry["methods"][name] = {
                    "cost": cost,
                    "score": score,
                    # each run's bound-normalised score (a baseline's episodes, a family's seeds)
                    "run_scores": None
                    if score is None
                    else protocol.bound_normalized_score(runs, h["zero"], h["clairvoyant"]).tolist(),
                    "closed": (h["design"] - cost) / span if span > 0 else None,
                    "learned": name not in BASELINE_NAMES and not keeps_its_base(name, env_id),
                }
        out[env_id] = entry
    return out


def _check_split(split: str) -> None:
    if split not in EPISODE_FILES:
        raise ValueError(f"split must be one of {sorted(EPISODE_FILES)}, got {split!r}")


def task_kwargs(env_id: str, split: str = "test") -> dict:
    """The env kwargs of a task's held-out episodes on ``split`` (none for the base task)."""
    _check_split(split)
    return {} if env_id == BASE_TASK else {"split": split}


def evaluate_task(env_id: str, policies, episodes: int = protocol.TEST_EPISODES, split: str = "test") -> Path:
    """Score ``policies`` on ``env_id``'s held-out episodes (seeds ``TEST_SEED ..``) under
    ``split``'s conditions; write and return its episodes file (:data:`EPISODE_FILES`)."""
    from agents.cli.evaluate import write_episodes
    from agents.evaluation import run_episodes
    from agents.factory import load_policy

    kwargs = task_kwargs(env_id, split)
    path = OUT / env_id / EPISODE_FILES[split]
    results = {}
    for name in policies:
        policy, venv = load_policy(name, env_id, episodes, kwargs)
        results[name], _ = run_episodes(policy, venv, protocol.TEST_SEED)
        venv.close()
        score = results[name]["score"]
        diverged = int(results[name]["diverged"].sum())
        print(f"{env_id:28s} {split:5s} {name:14s} cost {score.mean():9.3f} (diverged {diverged})")
    path.parent.mkdir(parents=True, exist_ok=True)
    labels = {name: policy_label(name) for name in results}
    directory = os.open(path.parent, os.O_RDONLY)
    try:  # another evaluation of the same task waits for this one (an flock on the folder): no row is lost
        fcntl.flock(directory, fcntl.LOCK_EX)
        kept = []  # the rows of the policies not scored now, as they are at this moment
        if path.is_file():
            with open(path, newline="") as handle:
                kept = [row for row in csv.DictReader(handle) if row["policy"] not in labels.values()]
        write_episodes(path, results, protocol.TEST_SEED, labels)
        if kept:  # append the other policies' rows, as they were
            with open(path, "a", newline="") as handle:
                writer = csv.DictWriter(handle, fieldnames=list(kept[0]))
                writer.writerows(kept)
    finally:
        os.close(directory)  # releases the lock
    return path


def trained_on(model_dir: str) -> str | None:
    """The task a model directory was trained on (its checked ``config.json``, or an APG policy's
    ``apg.json``), or ``None`` for a directory that is neither."""
    from agents import rundir

    if (Path(model_dir) / rundir.CONFIG).is_file():
        return rundir.read_run_config(model_dir)["env"]
    apg = Path(model_dir) / "apg.json"
    return json.loads(apg.read_text()).get("env") if apg.is_file() else None


def policy_label(name: str) -> str:
    """A policy's name in the suite's tables: a baseline's name, or a model directory's name
    (``results/models/<env>_<family>_s<seed>``) without its env: ``<family>_s<seed>``."""
    path = Path(name)
    if not path.is_dir():
        return name
    return path.name.split("_", 1)[1] if "_" in path.name else path.name


def read_costs(env_id: str, split: str = "test") -> dict[str, dict[int, float]]:
    """``{policy: {seed: cost}}`` from a task's committed episodes on ``split`` (:data:`EPISODE_FILES`);
    a one-line ``ValueError`` for a task that is not the suite's, a bad split, or no such file."""
    from riser_gym.registration import check_task_id

    _check_split(split)
    path = OUT / episodes_task(env_id) / EPISODE_FILES[split]
    if not path.is_file():
        check_task_id(env_id)  # a task that is not the suite's: say so first
        raise ValueError(
            f"{env_id} has no committed episodes on the {split} split ({path.relative_to(ROOT)}); "
            f"python -m results.suite{'' if split == 'test' else ' --split ' + split} --only {env_id} scores it"
        )
    costs: dict[str, dict[int, float]] = {}
    with open(path, newline="") as handle:
        for row in csv.DictReader(handle):
            costs.setdefault(row["policy"], {})[int(row["seed"])] = float(row["score"])
    return costs


def _runs(costs: dict[int, float]) -> np.ndarray:
    return np.array([costs[seed] for seed in sorted(costs)])


def method_runs(costs: dict[str, dict[int, float]]) -> dict[str, np.ndarray]:
    """Each method's runs on one task: a baseline's episode costs; a trained family's per-seed
    mean costs (its policies ``<family>_s<seed>`` grouped, in seed order)."""
    runs, trained = {}, {}
    for name, by_seed in costs.items():
        match = re.fullmatch(r"(?P<family>.+)_s(?P<seed>\d+)", name)
        if match and name not in BASELINE_NAMES:
            trained.setdefault(match["family"], []).append((int(match["seed"]), _runs(by_seed).mean()))
        else:
            runs[name] = _runs(by_seed)
    for family, seeds in trained.items():
        runs[family] = np.array([cost for _, cost in sorted(seeds)])
    return runs


@functools.cache
def _suite_families() -> dict:
    """The manifest's suite families, read once a process (a page's build asks for them per method)."""
    from results.manifest import load

    return load().suite


def keeps_its_base(family_id: str, env_id: str) -> bool:
    """Whether every model of a suite family scored on ``env_id`` selected its untrained start:
    a residual run that kept its base law (:func:`selected_validation`), which is then the
    design itself, not a learned policy."""
    family = _suite_families().get(family_id)
    train_env = None if family is None or family.curves != "validation" else family.env_for(env_id)
    return train_env is not None and all(selected_validation(d)[1] for d in family.model_dirs(train_env))


def head_to_head(env_id: str, reps: int = 10_000, seed: int = 0, test_model: bool = True) -> dict | None:
    """The best trained method (a family that kept its base law left out: :func:`keeps_its_base`)
    against the best design on one task (zero control among them: on VIV v2 doing nothing is
    the best policy found, and a learned agent that beats only the feedback designs there has not
    beaten the best design), by mean cost: the
    difference of their mean costs (baseline minus learned, so positive means the learned one is
    better) with a 95 % two-level bootstrap interval
    (training seeds and episodes resampled, the episodes paired between the two).
    ``test_model=False`` leaves out the designs that read the test split's scenario model
    (``Baseline.test_model``), so both sides know only the training split. ``None`` where no
    trained method was scored."""
    costs = read_costs(env_id)
    trained: dict[str, dict[int, dict[int, float]]] = {}
    for name, by_seed in costs.items():
        match = re.fullmatch(r"(?P<family>.+)_s(?P<seed>\d+)", name)
        if match and name not in BASELINE_NAMES:
            trained.setdefault(match["family"], {})[int(match["seed"])] = by_seed
    trained = {family: runs for family, runs in trained.items() if not keeps_its_base(family, env_id)}
    if not trained:
        return None
    designs = {
        name: _runs(by_seed)
        for name, by_seed in costs.items()
        if name in BASELINE_NAMES and (test_model or not BASELINES[name].test_model)
    }
    episodes = sorted(next(iter(costs.values())))
    learned = {
        family: np.array([[runs[s][e] for e in episodes] for s in sorted(runs)]) for family, runs in trained.items()
    }  # (seeds, episodes)
    best_learned = min(learned, key=lambda f: learned[f].mean())
    best_design = min(designs, key=lambda d: designs[d].mean())
    agent, design = learned[best_learned], designs[best_design]
    rng = np.random.default_rng(seed)
    n_seeds, n_episodes = agent.shape
    seeds = rng.integers(0, n_seeds, size=(reps, n_seeds))
    picks = rng.integers(0, n_episodes, size=(reps, n_episodes))
    differences = design[picks].mean(axis=1) - agent[seeds[:, :, None], picks[:, None, :]].mean(axis=(1, 2))
    low, high = np.percentile(differences, [2.5, 97.5])
    return {
        "learned": best_learned,
        "design": best_design,
        "learned_cost": float(agent.mean()),
        "design_cost": float(design.mean()),
        "difference": float(design.mean() - agent.mean()),
        "interval": [float(low), float(high)],
        "seeds": int(n_seeds),
        "episodes": int(n_episodes),
    }


def transfer() -> dict:
    """``{env id: {method: [training split, test split]}}``: each method's mean cost on the same
    held-out seeds under the training split's conditions and under the test split's, for the
    tasks with committed training-split episodes (``--split train``) and the methods scored on
    both. A baseline's mean is over the episodes, a trained family's over its seeds' means (as in
    :func:`method_runs`). Their ratio is the cost of the transfer to the test split's conditions
    alone: the seeds, the models and the selection are the same on both sides."""
    out: dict[str, dict[str, list[float]]] = {}
    for *_, env_id in suite_tasks():
        if not (OUT / env_id / EPISODE_FILES["train"]).is_file():
            continue
        train, test = (method_runs(read_costs(env_id, split)) for split in ("train", "test"))
        out[env_id] = {m: [float(train[m].mean()), float(test[m].mean())] for m in test if m in train}
    return out


def probability_of_improvement(scores_x: np.ndarray, scores_y: np.ndarray) -> float:
    """``P(X > Y)`` averaged over tasks, ties counting one half, of two ``(runs, tasks)``
    matrices: rliable's ``metrics.probability_of_improvement`` (the Mann-Whitney U count over the
    ``n x m`` pairs of each task), without its ``scipy.stats.mannwhitneyu`` call per task and
    bootstrap replicate, whose argument checking took 90 % of :func:`build`. Tested equal to
    rliable's (tests/project/test_suite_results.py); rliable still does the bootstrap."""
    x = np.asarray(scores_x, dtype=float)[:, None, :]  # (n, 1, tasks)
    y = np.asarray(scores_y, dtype=float)[None, :, :]  # (1, m, tasks)
    wins = np.count_nonzero(x > y, axis=(0, 1)) + 0.5 * np.count_nonzero(x == y, axis=(0, 1))
    return float(np.mean(wins / (x.shape[0] * y.shape[1])))


def build(tasks=None) -> dict:
    """The suite's numbers from the committed CSVs: per task the costs and normalised scores of
    every method, and the rliable aggregates over the suite and over its hard level."""
    from rliable import library, metrics

    from agents.reporting import bootstrap_intervals, seeded_global_rng, summarize

    tasks = tasks or suite_tasks()
    per_task, normalized = {}, {}
    methods = list(SUITE_BASELINES)
    for scenario, level, env_id in [("base", "random", BASE_TASK), *tasks]:
        by_method = method_runs(read_costs(env_id))
        zero, lqg = (by_method[name].mean() for name in protocol.NORMALIZATION_REFERENCES)
        entry = {"scenario": scenario, "level": level, "references": {"zero": zero, "lqg": lqg}, "methods": {}}
        for name in [m for m in by_method if m not in methods]:
            methods.append(name)
        for name, runs in by_method.items():
            scores = protocol.normalized_score(runs, zero, lqg)
            entry["methods"][name] = {"cost": summarize(runs), "normalized": summarize(scores)}
            if env_id != BASE_TASK:
                normalized.setdefault(name, {})[env_id] = scores
        per_task[env_id] = entry
    suite_ids = [env_id for *_, env_id in tasks]
    hard_ids = hard_tasks(tasks)
    duel_ids = head_to_head_tasks(tasks)
    complete = [m for m in methods if set(suite_ids) <= set(normalized.get(m, {}))]

    def matrix(name, ids):
        return np.stack([normalized[name][env_id] for env_id in ids], axis=1)  # (runs, tasks)

    aggregates = {}
    for label, ids in (("all", suite_ids), ("hard", hard_ids)):
        present = [  # scored on every task of ids, with as many runs on each (rliable's matrix)
            m
            for m in methods
            if set(ids) <= set(normalized.get(m, {})) and len({len(normalized[m][t]) for t in ids}) == 1
        ]
        scores = {m: matrix(m, ids) for m in present}
        points, bounds = bootstrap_intervals(
            scores, lambda x: np.array([metrics.aggregate_iqm(x), metrics.aggregate_mean(x)])
        )
        pairs = {m: [scores[m], scores["lqg"]] for m in present if m != "lqg"}
        poi_points, poi_bounds = bootstrap_intervals(pairs, probability_of_improvement) if pairs else ({}, {})
        aggregates[label] = {
            m: {
                "iqm": [float(points[m][0]), float(bounds[m][0, 0]), float(bounds[m][1, 0])],
                "mean": [float(points[m][1]), float(bounds[m][0, 1]), float(bounds[m][1, 1])],
                **(
                    {"p_improvement_over_lqg": [float(poi_points[m]), *map(float, poi_bounds[m][:, 0])]}
                    if m in pairs
                    else {}
                ),
            }
            for m in present
        }
    with seeded_global_rng(0):
        profiles, profile_cis = library.create_performance_profile(
            {m: matrix(m, suite_ids) for m in complete}, TAUS, reps=500
        )
    return {
        "protocol": {
            "test_seed": protocol.TEST_SEED,
            "episodes": protocol.TEST_EPISODES,
            "split": "test",
            "normalization": "(J_zero - J) / (J_zero - J_LQG)",
        },
        "tasks": per_task,
        "methods": methods,
        "aggregates": aggregates,
        "headroom": (headroom := headroom_entries()),
        "bound_aggregates": bound_aggregates(headroom),
        "bound_aggregates_unsolved": bound_aggregates(headroom, unsolved_only=True),
        "v2_hard": cost_table(v2_hard_tasks()),
        "offshore": offshore_family(),
        "ladders": budget_ladders(),
        "head_to_head": {env_id: head_to_head(env_id) for env_id in duel_ids},
        "head_to_head_training_knowledge": {env_id: head_to_head(env_id, test_model=False) for env_id in duel_ids},
        "transfer": transfer(),
        "profiles": {m: profiles[m].tolist() for m in complete},
        "profile_cis": {m: profile_cis[m].tolist() for m in complete},
        "taus": TAUS.tolist(),
    }


def _stat(stat: dict, digits: int = 2) -> str:
    if not math.isfinite(stat["ci95"]):
        return f"{stat['mean']:.{digits}f}"
    return f"{stat['mean']:.{digits}f} ± {stat['ci95']:.{digits}f}"


def markdown(data: dict) -> str:
    """The suite table: one row per method, one column per task (normalised score, mean ± 95 %
    half-width), then the aggregates; and the costs behind it."""
    tasks = [t for t in data["tasks"] if t != BASE_TASK]
    head = ["method", *(f"{data['tasks'][t]['scenario']} {data['tasks'][t]['level']}" for t in tasks)]
    head += ["IQM, all [95% CI]", "IQM, hard [95% CI]", "P(better than LQG), all"]
    lines = [
        f"Normalised score `(J_zero - J) / (J_zero - J_LQG)` on the test split, {data['protocol']['episodes']} "
        f"held-out episodes per task (seeds {data['protocol']['test_seed']}+; 0 = zero control, 1 = LQG on the "
        "nominal linear model, higher is better); a cell is the mean ± 95% half-width over the runs (a "
        "baseline's episodes, a trained method's training seeds). IQM and probability of improvement: rliable, "
        "stratified bootstrap over the runs within each task. Generated by `python -m results.suite`.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for method in data["methods"]:
        cells = [
            _stat(data["tasks"][t]["methods"][method]["normalized"]) if method in data["tasks"][t]["methods"] else "-"
            for t in tasks
        ]
        for label in ("all", "hard"):
            agg = data["aggregates"][label].get(method)
            cells.append(f"{agg['iqm'][0]:.2f} [{agg['iqm'][1]:.2f}, {agg['iqm'][2]:.2f}]" if agg else "-")
        poi = data["aggregates"]["all"].get(method, {}).get("p_improvement_over_lqg")
        cells.append(f"{poi[0]:.2f} [{poi[1]:.2f}, {poi[2]:.2f}]" if poi else "-")
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    lines += [
        "",
        f"Episode cost `J` (lower is better), mean ± 95% half-width; `{BASE_TASK}` is the base task every "
        "scenario adds its model to (each design's nominal score).",
        "",
    ]
    lines += _headroom_lines(data)
    lines += _bound_aggregate_lines(data)
    lines += _v2_lines(data)
    lines += _offshore_lines(data)
    lines += _ladder_lines(data)
    lines += _head_to_head_lines(data)
    lines += _transfer_lines(data)
    lines += _nominal_lines(data)
    all_tasks = list(data["tasks"])
    head = ["method", *(f"{data['tasks'][t]['scenario']} {data['tasks'][t]['level']}" for t in all_tasks)]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for method in data["methods"]:
        cells = [
            _stat(data["tasks"][t]["methods"][method]["cost"], 1) if method in data["tasks"][t]["methods"] else "-"
            for t in all_tasks
        ]
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def readme_table(data: dict) -> str:
    """The README's suite table: each method's normalised score (and mean cost) on every hard
    task, and its IQM over all tasks and over the hard level where it was scored on all of them;
    the manifest's ablations (``status: ablation``) are in results/suite.md only."""
    from results.manifest import load

    ablations = {key for key, family in load().suite.items() if "current" not in family.status.values()}
    hard = [t for t, entry in data["tasks"].items() if entry["level"] == "hard"]
    head = ["method", *(f"{data['tasks'][t]['scenario']} hard (cost)" for t in hard), "IQM, all", "IQM, hard"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    shown = [m for m in data["methods"] if m not in ablations and any(m in data["tasks"][t]["methods"] for t in hard)]
    for method in shown:
        cells = []
        for t in hard:
            entry = data["tasks"][t]["methods"].get(method)
            cells.append(f"{_stat(entry['normalized'])} ({entry['cost']['mean']:.1f})" if entry else "-")
        for label in ("all", "hard"):
            agg = data["aggregates"][label].get(method)
            cells.append(f"{agg['iqm'][0]:.2f} [{agg['iqm'][1]:.2f}, {agg['iqm'][2]:.2f}]" if agg else "-")
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _transfer_lines(data: dict) -> list[str]:
    """Each method's cost on the training split's conditions beside its test cost (same seeds):
    one row per method, one column per task with training-split episodes."""
    tasks = list(data["transfer"])
    if not tasks:
        return []
    methods = [m for m in data["methods"] if any(m in data["transfer"][t] for t in tasks)]
    lines = [
        f"Transfer: each method's mean cost on the held-out seeds {protocol.TEST_SEED}-"
        f"{protocol.TEST_SEED + protocol.TEST_EPISODES - 1} under the training split's conditions (what training "
        "drew; `python -m results.suite --split train` scores them) -> under the test split's, and their ratio: "
        "what the change of conditions alone costs. A trained family's cost is the mean over its seeds.",
        "",
        "| method | " + " | ".join(f"`{t}`" for t in tasks) + " |",
        "|---|" + "---|" * len(tasks),
    ]
    for method in methods:
        cells = []
        for t in tasks:
            pair = data["transfer"][t].get(method)
            cells.append(f"{pair[0]:.1f} -> {pair[1]:.1f} ({pair[1] / pair[0]:.2f}x)" if pair else "-")
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return [*lines, ""]


def _nominal_lines(data: dict) -> list[str]:
    """Each model-based design's cost on every task relative to its nominal score, its cost on
    the base task (how far the scenario pushes it off its design point)."""
    base = data["tasks"][BASE_TASK]["methods"]
    tasks = [t for t in data["tasks"] if t != BASE_TASK]
    designs = [m for m in data["methods"] if m in BASELINE_NAMES and m != "zero"]
    head = [
        "design",
        f"nominal cost ({BASE_TASK})",
        *(f"{data['tasks'][t]['scenario']} {data['tasks'][t]['level']}" for t in tasks),
    ]
    lines = [
        "Each model-based design's mean cost on a task divided by its nominal cost (its mean cost on "
        f"`{BASE_TASK}`, the task the scenario is added to, on the same seeds): how far the scenario pushes "
        "the design from its nominal score.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for m in designs:
        # a scenario-aware design is LQG on the base task (tests/baselines/test_aware.py)
        nominal = base[m if m in base else "lqg"]["cost"]["mean"]
        cells = [f"{nominal:.1f}" + ("" if m in base else " (LQG's)")]
        for t in tasks:
            entry = data["tasks"][t]["methods"].get(m)
            cells.append(f"{entry['cost']['mean'] / nominal:.2f}x" if entry else "-")
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return [*lines, ""]


def _pm(stat: dict) -> str:
    return _stat(stat, 1 if stat["mean"] >= 100 else 2)


def _percent(entry: dict) -> str:
    """The headroom in per cent, with its paired 95 % half-width where there are episodes to give one."""
    half = entry["headroom_ci95"]
    return f"{100 * entry['headroom']:.1f} %" + ("" if not math.isfinite(half) else f" ± {100 * half:.1f}")


#: The row of :func:`bound_aggregates` that scores each task's own best design.
BEST_DESIGN = "best design (each task's)"


def bound_aggregates(headroom: dict[str, dict | None], unsolved_only: bool = False) -> dict:
    """The IQM and mean over suite v2's hard tasks (with ``unsolved_only``, those whose best design
    is not within :data:`results.bounds.SOLVED_HEADROOM` of the bound) of the bound-normalised score
    ``(J_zero - J) / (J_zero - J_clair)`` on each bound's episodes, with rliable's stratified-bootstrap
    95 % intervals, for every method scored on all of them with as many runs on each (a baseline's
    episodes, a family's seeds), and for each task's own best design as one row (:data:`BEST_DESIGN`):
    ``{"tasks": [...], "methods": {name: {"iqm": [point, low, high],
    "mean": [...]}}}``. Unlike the v1 score, whose scale is nominal LQG's distance to zero control,
    the bound never lies on the wrong side of zero control, so no task's scale is degenerate."""
    from rliable import metrics

    from agents.reporting import bootstrap_intervals

    tasks = [
        t
        for t in v2_hard_tasks()
        if headroom.get(t) and headroom[t].get("methods") and not (unsolved_only and headroom[t]["solved"])
    ]
    names = [
        name
        for name in (headroom[tasks[0]]["methods"] if tasks else {})
        if all(headroom[t]["methods"].get(name, {}).get("run_scores") is not None for t in tasks)
        and len({len(headroom[t]["methods"][name]["run_scores"]) for t in tasks}) == 1
    ]
    if not names:
        return {"tasks": tasks, "methods": {}}
    scores = {name: np.array([headroom[t]["methods"][name]["run_scores"] for t in tasks]).T for name in names}
    designs = [headroom[t]["methods"].get(headroom[t]["design"], {}).get("run_scores") for t in tasks]
    if all(d is not None for d in designs) and len({len(d) for d in designs}) == 1:
        scores[BEST_DESIGN] = np.array(designs).T  # each task's own best design (its bound's `design`)
    points, bounds = bootstrap_intervals(
        scores, lambda x: np.array([metrics.aggregate_iqm(x), metrics.aggregate_mean(x)])
    )
    return {
        "tasks": tasks,
        "methods": {
            name: {
                "iqm": [float(points[name][0]), float(bounds[name][0, 0]), float(bounds[name][1, 0])],
                "mean": [float(points[name][1]), float(bounds[name][0, 1]), float(bounds[name][1, 1])],
            }
            for name in sorted(scores, key=lambda n: -points[n][0])
        },
    }


def _bound_aggregate_lines(data: dict) -> list[str]:
    """The bound-normalised aggregates (:func:`bound_aggregates`): over every v2 hard task, and over
    the unsolved ones."""
    every, unsolved = data.get("bound_aggregates", {}), data.get("bound_aggregates_unsolved", {})
    if not every.get("methods"):
        return []

    def cell(agg, name, key):
        m = agg.get("methods", {}).get(name)
        return "-" if m is None else f"{m[key][0]:.2f} [{m[key][1]:.2f}, {m[key][2]:.2f}]"

    lines = [
        "The bound-normalised score `(J_zero - J) / (J_zero - J_clair)` (0 = zero control, 1 = the clairvoyant "
        "bound) aggregated over suite v2's hard tasks on each bound's test episodes: IQM and mean with 95% "
        "stratified-bootstrap intervals (rliable), for every method scored on all of them; over all five, and "
        "over the unsolved ones (" + ", ".join(f"`{t}`" for t in unsolved.get("tasks", [])) + "). VIV v2's "
        "span `J_zero - J_clair` is 2 % of `J_zero` (zero control is its best design), so every feedback law's "
        "score there is far below 0 and weighs on the mean over all five.",
        "",
        "| method | IQM, all v2 hard | mean, all v2 hard | IQM, unsolved | mean, unsolved |",
        "|---|---|---|---|---|",
    ]
    for name in every["methods"]:
        cells = [cell(every, name, "iqm"), cell(every, name, "mean"), cell(unsolved, name, "iqm")]
        lines.append(f"| {name} | " + " | ".join([*cells, cell(unsolved, name, "mean")]) + " |")
    return [*lines, ""]


def _best_learned(entry: dict) -> str | None:
    learned = [n for n, m in entry["methods"].items() if m["learned"]]
    return min(learned, key=lambda n: entry["methods"][n]["cost"]) if learned else None


def readme_headroom(data: dict) -> str:
    """The README's summary of suite v2's hard tasks: per task how much is left below its best
    design (the headroom and its estimation part), and how much of it the best learned method takes."""
    lines = [
        "| v2 hard task | best design | left (estimation) | best learned: share closed |",
        "|---|---|---|---|",
    ]
    for env_id in v2_hard_tasks():
        e = data["headroom"].get(env_id)
        if e is None:
            lines.append(f"| `{env_id}` | - | no bound yet | - |")
            continue
        best = _best_learned(e)
        closed = "none trained" if best is None else f"{best}: {100 * e['methods'][best]['closed']:+.0f} %"
        solved = ", solved" if e["solved"] else ""
        lines.append(
            f"| `{env_id}` | `{e['design']}` | {_percent(e)} ({100 * e['estimation']:.1f}){solved} | {closed} |"
        )
    return "\n".join(lines)


def _headroom_lines(data: dict) -> list[str]:
    """Suite v2's headroom table (:func:`headroom_entries`): per task its references and bound,
    the headroom and whether it is solved, and the best learned method on the bound's episodes."""
    from results import bounds

    entries = data.get("headroom", {})
    lines = [
        "How much is left to win (suite v2's hard tasks and the base tasks; `python -m results.bounds` writes "
        "the bounds, results/bounds.md the method): on each bound's test episodes, zero control's cost "
        "`J_zero`, the best model-based design's `J_design`, the full-information reference `J_full` (the "
        "design's law on the true state) and the clairvoyant bound `J_clair` (mean ± 95% half-width over the "
        "episodes); the headroom `(J_design - J_clair) / J_design`, split into estimation and preview; "
        f"solved where it is below {100 * bounds.SOLVED_HEADROOM:.0f} %. The best learned method's cost on "
        "the same episodes, its bound-normalised score `(J_zero - J) / (J_zero - J_clair)` (0 = zero "
        "control, 1 = the bound) and the share of the design's headroom it closes (negative: worse than the "
        "design). A task whose settings are unchanged from v1 (actuator, sensor faults) is v1's episodes.",
        "",
        "| task | episodes | `J_zero` | `J_design` | `J_full` | `J_clair` | headroom (estimation / preview) | "
        "solved | best learned: cost, score, headroom closed |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for env_id, e in entries.items():
        if e is None:
            lines.append(f"| `{env_id}` | no bound yet | | | | | | | |")
            continue
        best = _best_learned(e)
        if best is None:
            agent = "none trained" if env_id not in HEADROOM_TASKS else "-"
        else:
            m = e["methods"][best]
            score = "-" if m["score"] is None else f"{m['score']:.2f}"
            closed = "-" if m["closed"] is None else f"{100 * m['closed']:+.0f} %"
            agent = f"{best}: {m['cost']:.2f}, {score}, {closed}"
        lines.append(
            f"| `{env_id}` | {len(e['seeds'])} | {_pm(e['zero_cost'])} | {_pm(e['design_cost'])} (`{e['design']}`) | "
            f"{_pm(e['full_information_cost'])} | {_pm(e['clairvoyant_cost'])} | {_percent(e)} "
            f"({100 * e['estimation']:.1f} / {100 * e['preview']:.1f}) | {'**yes**' if e['solved'] else 'no'} | "
            f"{agent} |"
        )
    return [*lines, ""]


def cost_table(env_ids) -> dict[str, dict[str, dict]]:
    """``{task: {method: cost summary}}``: every committed method on each of ``env_ids`` that has
    committed test episodes (its own or, for a v2 task with v1's settings, v1's:
    :func:`episodes_task`); a trained family's runs are its seeds, a baseline's its episodes."""
    from agents.reporting import summarize

    out = {}
    for env_id in env_ids:
        if (OUT / episodes_task(env_id) / EPISODE_FILES["test"]).is_file():
            out[env_id] = {name: summarize(runs) for name, runs in method_runs(read_costs(env_id)).items()}
    return out


def offshore_family() -> dict[str, dict[str, dict]]:
    """Every committed method on each level of the composite offshore family (:func:`cost_table`)."""
    return cost_table(scenarios.suite(2)["offshore"].values())


#: A doubling of a method's budget that lowers its selected validation cost by less than this
#: share is the method's plateau on that task (issue 33's rule for how long to train).
PLATEAU_GAIN = 0.02
#: A family id's budget suffix: ``suite_ppo_scratch_8m`` is ``suite_ppo_scratch`` at 8M env steps.
_BUDGET_SUFFIX = re.compile(r"_\d+m$")


def selected_validation(d: Path) -> tuple[float, bool]:
    """The validation cost of the model a run selected: the least of its periodic validation
    costs (``evaluations.json``: the training split's validation seeds), the one its
    ``best_model.zip`` was saved at; and whether that is its untrained start (the evaluation at
    step 0 that a residual run makes: its base law, ``--evaluate-start``)."""
    best = min(json.loads((d / "evaluations.json").read_text()), key=lambda r: r["score"])
    return best["score"], best["timesteps"] == 0


def ladder_steps(costs: dict[int, float]) -> list[dict]:
    """One method's budgets on one task, in order of budget: ``{"env_steps", "cost", "change",
    "doubling", "plateau"}``, ``change`` the relative change of the selected validation cost
    from the budget before (``None`` for the first), ``doubling`` whether this budget is twice
    that one, ``plateau`` whether it is a doubling that lowered the cost by less than
    :data:`PLATEAU_GAIN` (a wider step says nothing about a doubling)."""
    steps, previous = [], None
    for env_steps in sorted(costs):
        cost = float(costs[env_steps])
        change = None if previous is None else cost / previous[1] - 1
        doubling = previous is not None and env_steps == 2 * previous[0]
        plateau = doubling and change > -PLATEAU_GAIN
        steps.append({"env_steps": env_steps, "cost": cost, "change": change, "doubling": doubling, "plateau": plateau})
        previous = (env_steps, cost)
    return steps


def budget_ladders() -> dict[str, dict[str, dict]]:
    """``{training env: {family without its budget: {"method", "budgets", "seeds", "untrained",
    "current"}}}``: every suite family of the manifest that selects on validation, its families at
    other budgets (the same id with another ``_<n>m``) gathered, each budget's selected validation
    cost the mean over its seeds (:func:`selected_validation`, :func:`ladder_steps`; ``untrained``:
    per budget, how many seeds selected their untrained start; ``current``: per budget, whether
    that family is the suite's own setting of its method on the task, ``status: current``, not an
    ablation), the methods of a task ordered by their cost at the smallest budget."""
    from agents.run import RunConfig

    gathered: dict[str, dict[str, dict]] = {}
    for family in _suite_families().values():
        if family.curves != "validation":
            continue
        for env_id in family.envs:
            dirs = family.model_dirs(env_id)
            config = RunConfig.load(dirs[0])
            fresh = {"method": family.method, **{k: {} for k in ("costs", "seeds", "untrained", "current")}}
            entry = gathered.setdefault(env_id, {}).setdefault(_BUDGET_SUFFIX.sub("", family.id), fresh)
            budget = config.env_steps
            selected = [selected_validation(d) for d in dirs]
            entry["costs"][budget] = float(np.mean([cost for cost, _ in selected]))
            entry["seeds"][budget] = len(dirs)
            entry["untrained"][budget] = sum(start for _, start in selected)
            entry["current"][budget] = family.status[env_id] == "current"
    out = {}
    for env_id, chains in gathered.items():
        ladders = {
            chain: {
                "method": e["method"],
                "budgets": ladder_steps(e["costs"]),
                "seeds": e["seeds"],
                "untrained": e["untrained"],
                "current": e["current"],
            }
            for chain, e in chains.items()
        }
        out[env_id] = dict(
            sorted(ladders.items(), key=lambda kv: (kv[1]["budgets"][0]["env_steps"], kv[1]["budgets"][0]["cost"]))
        )
    return out


def strongest_at_1m(chains: dict[str, dict], n: int = 2) -> list[str]:
    """The ``n`` strongest methods of one task's budget ladders (:func:`budget_ladders`) by their
    selected validation cost at 1M env steps, the ones issue 33's plateau rule runs on: among the
    suite's own settings of each method (``current``; a variant such as a task-tuned recipe or
    another exploration is an ablation of its method, not another method), and only those that
    learned (a residual whose every seed kept its untrained start is its base law)."""
    at_1m = sorted(
        (s["cost"], chain)
        for chain, c in chains.items()
        for s in c["budgets"]
        if s["env_steps"] == 1_000_000 and c["current"][1_000_000] and c["untrained"][1_000_000] < c["seeds"][1_000_000]
    )
    return [chain for _, chain in at_1m[:n]]


def _ladder_lines(data: dict) -> list[str]:
    """The budgets table: per task and method, the selected validation cost at each budget, the
    change per step, and whether a doubling has reached the plateau."""
    ladders = data.get("ladders", {})
    if not ladders:
        return []
    budgets = sorted({s["env_steps"] for chains in ladders.values() for c in chains.values() for s in c["budgets"]})
    lines = [
        "Budgets and plateaus: each trained method's selected validation cost (the least of its periodic "
        "validation costs on the training split's validation episodes, mean over its seeds; lower is better) at each "
        "budget in env steps, with its change from the budget before. A method is at its plateau where doubling "
        f"its budget lowers that cost by less than {100 * PLATEAU_GAIN:.0f} %. Per task the methods are in order of "
        "their cost at their smallest budget; the two strongest at 1M env steps that learned, among the suite's own "
        "settings of each method (an ablation such as a task-tuned recipe is not another method), are in bold (a "
        "cell marked *base* is a residual run's untrained start, its base law, selected by every seed). A longer run "
        "selects among more evaluations, which biases its minimum down a little. Built from the committed "
        "`evaluations.json` of each model (`python -m results.suite --no-evaluate`).",
        "",
        "| task | method (family) | " + " | ".join(f"{b / 1e6:g}M" for b in budgets) + " | plateau |",
        "|---|---|" + "---|" * (len(budgets) + 1),
    ]
    for env_id, chains in ladders.items():
        strongest = set(strongest_at_1m(chains))
        for chain, c in chains.items():
            by_budget = {s["env_steps"]: s for s in c["budgets"]}
            cells = []
            for b in budgets:
                s = by_budget.get(b)
                change = "" if s is None or s["change"] is None else f" ({100 * s['change']:+.1f} %)"
                base = s is not None and c["untrained"][b] == c["seeds"][b]
                cells.append("" if s is None else f"{s['cost']:.3g}{change}" + (" *base*" if base else ""))
            reached = [s for s in c["budgets"] if s["plateau"]]
            last = c["budgets"][-1]
            if reached:
                verdict = f"yes, at {reached[0]['env_steps'] / 1e6:g}M"
            elif len(c["budgets"]) == 1:
                verdict = "one budget"
            elif last["doubling"]:
                verdict = f"no (last doubling {100 * last['change']:+.1f} %)"
            else:
                verdict = "no doubling measured"
            name = f"**{c['method']}**" if chain in strongest else c["method"]
            lines.append(f"| `{env_id}` | {name} (`{chain}`) | " + " | ".join(cells) + f" | {verdict} |")
    return [*lines, ""]


def _cost_lines(table: dict[str, dict[str, dict]], caption: str) -> list[str]:
    """A cost table (:func:`cost_table`) as markdown: each method's mean cost (± 95% half-width)
    on each task, in the order the methods first appear."""
    if not table:
        return []
    tasks = list(table)
    methods = list(dict.fromkeys(m for task in tasks for m in table[task]))
    lines = [caption, "", "| method | " + " | ".join(f"`{t}`" for t in tasks) + " |", "|---|" + "---|" * len(tasks)]
    for m in methods:
        cells = [_pm(table[t][m]) if m in table[t] else "-" for t in tasks]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return [*lines, ""]


def _v2_lines(data: dict) -> list[str]:
    """Suite v2's hard tasks: every method's test cost (the 20 held-out episodes)."""
    return _cost_lines(
        data.get("v2_hard", {}),
        "Suite v2's hard tasks: mean episode cost ± 95% half-width on the test split, 20 held-out episodes "
        "(a trained method: over its training seeds); actuator and sensor faults v2 are v1's tasks and "
        "episodes. Scored by `python -m results.suite --only <task>` (one task a call).",
    )


def _offshore_lines(data: dict) -> list[str]:
    """The composite family's table: each method's mean cost (± 95% half-width) at each level."""
    levels = list(data.get("offshore", {}))
    return _cost_lines(
        data.get("offshore", {}),
        "The composite offshore family (VIV, heave, the actuator and sensor faults at once; "
        f"`python -m results.suite --only {' '.join(levels)}`): mean episode cost ± 95% half-width on the test "
        "split, 20 held-out episodes per level.",
    )


def _head_to_head_lines(data: dict) -> list[str]:
    rows = [(env_id, "any", h) for env_id, h in data["head_to_head"].items() if h]
    rows += [
        (env_id, "the training split's", h)
        for env_id, h in data.get("head_to_head_training_knowledge", {}).items()
        if h and h["design"] != data["head_to_head"][env_id]["design"]
    ]
    if not rows:
        return []
    lines = [
        "Hard level, head to head (the v1 suite's hard tasks, then suite v2's with episodes of their own): the best "
        "trained method against the best design (zero control among them), by mean episode cost on the test split; "
        "the difference is the design's cost minus the "
        "learned one's (positive: learning wins), with a 95% two-level bootstrap interval (training seeds and "
        "paired episodes resampled). Designs of any knowledge, then, where the best differs, only those that "
        "know the training split's scenario model, as the agents do (`test_model` in baselines/registry.py).",
        "",
        "| task | designs knowing | best learned | cost | best design | cost | difference [95% CI] | learning wins |",
        "|---|---|---|---|---|---|---|---|",
    ]
    order = list(data["head_to_head"])
    for env_id, knowing, h in sorted(rows, key=lambda row: order.index(row[0])):
        low, high = h["interval"]
        verdict = "yes" if low > 0 else "no (design better)" if high < 0 else "not resolved"
        lines.append(
            f"| `{env_id}` | {knowing} | {h['learned']} ({h['seeds']} seeds) | {h['learned_cost']:.3g} | "
            f"{h['design']} | "
            f"{h['design_cost']:.3g} | {h['difference']:+.3g} [{low:+.3g}, {high:+.3g}] | {verdict} |"
        )
    return [*lines, ""]


def plot(data: dict, path: Path) -> None:
    """rliable's interval plot of the aggregates and the performance profile."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = max(len(agg) for agg in data["aggregates"].values())
    fig, axes = plt.subplots(1, 3, figsize=(15, 0.45 * rows + 2.5), dpi=100)
    for ax, label in zip(axes[:2], ("all", "hard"), strict=True):
        agg = data["aggregates"][label]
        methods = list(agg)
        y = np.arange(len(methods))
        point = np.array([agg[m]["iqm"][0] for m in methods])
        low = np.array([agg[m]["iqm"][1] for m in methods])
        high = np.array([agg[m]["iqm"][2] for m in methods])
        ax.barh(y, high - low, left=low, height=0.6, alpha=0.6)
        ax.plot(point, y, "k|", markersize=14)
        ax.set_yticks(y, methods)
        ax.axvline(0.0, color="grey", lw=0.8)
        ax.axvline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xlabel("IQM of the normalised score (95% CI)")
        ax.set_title(f"{'all suite tasks' if label == 'all' else 'hard level'}")
    taus = np.array(data["taus"])
    for m in data["profiles"]:
        profile = np.array(data["profiles"][m])
        band = np.array(data["profile_cis"][m])
        (line,) = axes[2].plot(taus, profile, label=m)
        axes[2].fill_between(taus, band[0], band[1], color=line.get_color(), alpha=0.15)
    axes[2].set_xlabel("normalised score τ")
    axes[2].set_ylabel("fraction of runs with score > τ")
    axes[2].set_title("performance profile, all suite tasks")
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--no-evaluate", action="store_true", help="rebuild from the committed episodes.csv")
    parser.add_argument("--only", nargs="+", default=None, help="evaluate only these task ids")
    parser.add_argument("--policies", nargs="+", default=None, help="policies to score (default: the baselines)")
    parser.add_argument(
        "--split",
        choices=list(EPISODE_FILES),
        default="test",
        help="the conditions to evaluate under: the test split's (every table), or the training split's on the "
        "same seeds (the transfer table; default tasks: the hard level)",
    )
    args = parser.parse_args(argv)
    suite_ids = [env_id for *_, env_id in suite_tasks()]
    env_ids = [BASE_TASK, *suite_ids] if args.split == "test" else suite_ids
    if args.split == "test":  # suite v2's tasks, where their episodes are not v1's
        env_ids += [env_id for *_, env_id in suite_tasks(2) if episodes_task(env_id) == env_id]

    def fail(message: str) -> None:  # one line, as the CLIs answer
        parser.exit(2, f"results.suite: error: {message}\n")

    if args.only:
        unknown = sorted(set(args.only) - set(env_ids))
        if unknown:
            fail(f"--only: not suite tasks of the {args.split} split: {unknown}; they are {env_ids}")
    unknown = [p for p in args.policies or [] if p not in BASELINE_NAMES and not Path(p).is_dir()]
    if unknown:
        fail(f"--policies: {unknown} are neither baselines ({', '.join(BASELINE_NAMES)}) nor model directories")
    trained = {p: trained_on(p) for p in args.policies or [] if p not in BASELINE_NAMES}
    for env_id in args.only or []:  # a model scores on the task it was trained on (its label has no env)
        other = {p: env for p, env in trained.items() if env not in (None, env_id)}
        if other:
            fail(f"--policies: {sorted(other)} were trained on {sorted(set(other.values()))}, not on --only {env_id}")
    if not args.no_evaluate:
        default = env_ids if args.split == "test" else hard_tasks()
        for env_id in args.only or default:
            evaluate_task(env_id, args.policies or default_policies(env_id), split=args.split)
    data = build()
    DATA.write_text(json.dumps(data, indent=1) + "\n")
    TABLE.write_text(markdown(data))
    plot(data, FIGURE)
    plot_curves(CURVES)
    from results.aggregate import with_table

    readme = with_table(README.read_text(), readme_table(data), README_MARKERS)
    README.write_text(with_table(readme, readme_headroom(data), README_HEADROOM_MARKERS))
    print("wrote", ", ".join(str(p.relative_to(ROOT)) for p in (TABLE, DATA, FIGURE, CURVES, README)))


def default_policies(env_id: str) -> list[str]:
    """What a task is scored with: every suite baseline, and the manifest's suite models trained
    on it (``results/experiments.yaml``, ``suite:``)."""
    from results.manifest import load

    models = [d for family in load().suite.values() if env_id in family.envs for d in family.model_dirs(env_id)]
    missing = [str(d) for d in models if not any((d / f).is_file() for f in ("config.json", "apg.json"))]
    if missing:
        raise SystemExit(f"results/experiments.yaml lists suite models that are not committed: {missing}")
    return [*task_baselines(env_id), *(str(d.relative_to(ROOT)) for d in models)]


def _curve(d: Path, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """``(env steps, episode cost, training hours)`` of one run: its periodic validation
    (``evaluations.json``, validation seeds of the training split; the hours from each
    evaluation's ``wall_s``, ``None`` for a run trained before evaluations recorded it), or for
    APG (``curves: apg``) its training episodes' cost (``curve.json``: the cost per step of each
    window, times the episode's 1000 periods, averaged over an episode's windows; the crash
    charges are not in it; no hours)."""
    from agents.callbacks import WALL_CLOCK
    from agents.run import RunConfig

    if kind == "apg":
        config = json.loads((d / "apg.json").read_text())
        per_episode = max(1, 1000 // config["window"])
        cost = np.array([c["window_cost_per_step"] for c in json.loads((d / "curve.json").read_text())])
        episodes = cost[: len(cost) // per_episode * per_episode].reshape(-1, per_episode).mean(axis=1) * 1000
        steps = np.arange(1, len(episodes) + 1) * per_episode * config["window"] * config["batch"]
        return steps, episodes, None
    record = json.loads((d / "evaluations.json").read_text())
    scale = RunConfig.load(d).action_repeat  # a run counts decisions; a decision holds this many env steps
    hours = np.array([r[WALL_CLOCK] for r in record]) / 3600 if all(WALL_CLOCK in r for r in record) else None
    return np.array([r["timesteps"] for r in record]) * scale, np.array([r["score"] for r in record]), hours


def plot_curves(path: Path) -> None:
    """The learning curves of the suite's trained families (labelled by family), one column per
    task: the validation cost of the SB3 runs, the training episodes' cost of APG (dashed; :func:`_curve`), against
    env steps (top row) and against training hours on the machine that trained them (bottom
    row: the runs that record their wall clock)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from results.manifest import load

    families = load().suite
    tasks = sorted({env for family in families.values() for env in family.envs})
    if not tasks:
        return
    fig, axes = plt.subplots(2, len(tasks), figsize=(5 * len(tasks), 7.2), dpi=100, squeeze=False)
    for column, env_id in enumerate(tasks):
        by_steps, by_hours = axes[0][column], axes[1][column]
        for k, (name, family) in enumerate(families.items()):
            labelled = set()  # the axes this family's legend entry is on
            for d in family.model_dirs(env_id) if env_id in family.envs else []:
                steps, cost, hours = _curve(d, family.curves)
                style = dict(color=f"C{k % 10}", lw=1, ls="--" if family.curves == "apg" else "-")
                for ax, x in ((by_steps, steps), (by_hours, hours)):
                    if x is not None:
                        ax.plot(x, cost, label=None if ax in labelled else name, **style)
                        labelled.add(ax)
        by_steps.set_title(f"{env_id} (training split)")
        by_steps.set_xlabel("env steps")
        by_hours.set_xlabel("training hours (the 2-core machine that trained it)")
        for ax in (by_steps, by_hours):
            ax.set_ylabel("episode cost (lower is better)")
            ax.set_yscale("log")
            if ax.lines:
                ax.legend(fontsize=7)
            else:
                ax.text(0.5, 0.5, "no run records its wall clock", ha="center", va="center", transform=ax.transAxes)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


if __name__ == "__main__":
    main()
