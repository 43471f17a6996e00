"""Regenerate the docs' generated blocks from the code, as Gymnasium generates its env pages:

    python docs/generate.py            # rewrite the blocks in place
    python docs/generate.py --check    # exit 1 if a block is out of date (tests/project/test_docs.py)
    python docs/generate.py --record envs   # rerun a recorded command (docs/recordings.py), then rewrite

A block sits between ``<!-- generated:NAME -->`` and ``<!-- /generated:NAME -->``; everything
outside the markers is written by hand. The blocks: the registered task ids, the env's
docstring, the task's keyword arguments with their defaults (read from the ``TaskConfig``
dataclass), ``train.py``'s flags with their defaults (read from its parser) and every
algorithm's hyperparameters (read from the dataclasses of ``agents/config.py``), and the
recorded outputs of commands (speed figures, the main job's output: :mod:`recordings`).
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import inspect
import re
import sys
from pathlib import Path

import recordings  # docs/recordings.py, beside this script

ROOT = Path(__file__).resolve().parents[1]


def _rst_to_md(text: str) -> str:
    """The docstrings' reST inline markup as Markdown."""
    text = re.sub(r":(?:class|func|attr|data|mod|meth):`~?([^`]+)`", r"`\1`", text)
    return text.replace("``", "`")


def env_ids() -> str:
    import gymnasium as gym

    import riser_gym

    lines = ["| id | `max_episode_steps` | registered kwargs |", "|---|---|---|"]
    for env_id in [*riser_gym.ENV_IDS, *riser_gym.RESIDUAL_ENV_IDS]:
        spec = gym.spec(env_id)
        shown = {k: v for k, v in spec.kwargs.items() if k != riser_gym.registration.REGISTERED_ID}
        kwargs = ", ".join(f"`{k}={v!r}`" for k, v in shown.items()) or "(none: the defaults below)"
        lines.append(f"| `{env_id}` | {spec.max_episode_steps} | {kwargs} |")
    return "\n".join(lines)


def env_docstring() -> str:
    from riser_gym.envs.riser_env import RiserVesselEnv

    text = _rst_to_md(inspect.getdoc(RiserVesselEnv))
    return re.sub(r"^## ", "### ", text, flags=re.MULTILINE)


def _args_section(doc: str) -> dict[str, str]:
    """``{name: description}`` from a Google-style ``Args:`` section."""
    section = doc.split("Args:", 1)[1] if "Args:" in doc else ""
    found: dict[str, str] = {}
    name = None
    for line in section.splitlines():
        match = re.match(r"^\s{4}(\w+):\s*(.*)$", line)
        if match:
            name = match.group(1)
            found[name] = match.group(2)
        elif name and line.startswith(" " * 8):
            found[name] += " " + line.strip()
        elif line.strip() and not line.startswith(" "):
            break
    return found


def _default(field: dataclasses.Field):
    if field.default is not dataclasses.MISSING:
        return field.default
    if field.default_factory is not dataclasses.MISSING:
        return field.default_factory()
    return None


def _value(value) -> str:
    if dataclasses.is_dataclass(value):
        return f"`{type(value).__name__}()`"
    return f"`{value!r}`"


def task_kwargs() -> str:
    from riser_gym.envs.task import TaskConfig

    described = _args_section(inspect.getdoc(TaskConfig))
    lines = ["| kwarg | default | meaning |", "|---|---|---|"]
    for field in dataclasses.fields(TaskConfig):
        if not field.init:
            continue
        meaning = _rst_to_md(described.get(field.name, "")).replace("|", "\\|")
        lines.append(f"| `{field.name}` | {_value(_default(field))} | {meaning} |")
    return "\n".join(lines)


def train_flags() -> str:
    from agents.cli.train import build_parser

    lines = ["| flag | default | meaning |", "|---|---|---|"]
    for action in build_parser()._actions:
        if not action.option_strings or action.dest == "help":
            continue
        flags = " / ".join(f"`{flag}`" for flag in action.option_strings)
        default = "" if action.default in (None, argparse.SUPPRESS) else f"`{action.default!r}`"
        meaning = (action.help or "").replace("|", "\\|")
        lines.append(f"| {flags} | {default} | {meaning} |")
    return "\n".join(lines)


def hyperparameters() -> str:
    """The recipes' settings (agents/hyperparams/*.yml, the only tuned values): one table per
    algorithm, a column per recipe entry."""
    from agents.config import ALGORITHMS
    from agents.recipes import load_recipe
    from riser_gym import ENV_IDS

    tables = []
    for algo in ALGORITHMS:
        entries = [(env_id, residual) for residual in (False, True) for env_id in sorted(ENV_IDS)]
        recipes = [load_recipe(algo, env_id, residual) for env_id, residual in entries]
        names = [recipe.source.split("#", 1)[1] for recipe in recipes]
        lines = [f"**{algo}** (`{recipes[0].source.split('#', 1)[0]}`)", ""]
        lines += ["| setting | " + " | ".join(f"`{n}`" for n in names) + " |", "|---|" + "---|" * len(names)]
        settings = sorted({k for r in recipes for k in r if k not in ("hyperparameters", "task_kwargs")})
        for key in settings:
            lines.append(f"| `{key}` | " + " | ".join(_value(r[key]) if key in r else "-" for r in recipes) + " |")
        for key in sorted({k for r in recipes for k in r["hyperparameters"]}):
            cells = [_value(r["hyperparameters"][key]) if key in r["hyperparameters"] else "-" for r in recipes]
            lines.append(f"| `{key}` | " + " | ".join(cells) + " |")
        tables.append("\n".join(lines))
    return "\n\n".join(tables)


def suite_levels() -> str:
    """The suite's ids and, per scenario, level and split, the settings its table gives."""
    import json

    import riser_gym
    from riser_gym import scenarios

    lines = ["| scenario | level | id | training split | test split |", "|---|---|---|---|---|"]
    for scenario, levels in riser_gym.suite().items():
        for level, env_id in levels.items():
            settings = [scenarios.scenario_kwargs(scenario, level, split) for split in scenarios.SPLITS]
            cells = [", ".join(f"`{k}={json.dumps(v)}`" for k, v in kwargs.items()) for kwargs in settings]
            lines.append(f"| {scenario} | {level} | `{env_id}` | {cells[0]} | {cells[1]} |")
    return "\n".join(lines)


def suite_levels_v2() -> str:
    """Version 2's ids (issue 34) and, per scenario, level and split, the settings its table gives
    (the offshore family's are the union of the four, so only its ids are listed)."""
    import json

    import riser_gym
    from riser_gym import scenarios

    lines = ["| scenario | level | id | training split | test split |", "|---|---|---|---|---|"]
    for scenario, levels in riser_gym.suite(2).items():
        for level, env_id in levels.items():
            if scenario == "offshore":
                lines.append(
                    f"| {scenario} | {level} | `{env_id}` | the four scenarios' v2 {level} training splits "
                    "| their test splits |"
                )
                continue
            settings = [scenarios.scenario_kwargs(scenario, level, split, 2) for split in scenarios.SPLITS]
            cells = [", ".join(f"`{k}={json.dumps(v)}`" for k, v in kwargs.items()) for kwargs in settings]
            lines.append(f"| {scenario} | {level} | `{env_id}` | {cells[0]} | {cells[1]} |")
    return "\n".join(lines)


BLOCKS = {
    "docs/environments.md": {"env-ids": env_ids, "env-docstring": env_docstring, "task-kwargs": task_kwargs},
    "docs/suite.md": {"suite-levels": suite_levels, "suite-levels-v2": suite_levels_v2},
    "docs/training.md": {"train-flags": train_flags, "hyperparameters": hyperparameters},
}
for _name, _recording in recordings.RECORDINGS.items():
    BLOCKS.setdefault(_recording.doc, {})[f"recording-{_name}"] = functools.partial(recordings.block, _name)


def render(text: str, blocks: dict) -> str:
    for name, make in blocks.items():
        start, end = f"<!-- generated:{name} -->", f"<!-- /generated:{name} -->"
        if start not in text or end not in text:
            raise ValueError(f"the markers of block {name!r} are missing")
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        text = f"{head}{start}\n{make()}\n{end}{tail}"
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="report out-of-date blocks, change nothing")
    parser.add_argument(
        "--record",
        nargs="+",
        choices=[*recordings.RECORDINGS, "all"],
        default=[],
        help="rerun these recorded commands first (all: every one)",
    )
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    for name in list(recordings.RECORDINGS) if "all" in args.record else args.record:
        print(f"recording {name} ...", flush=True)
        recordings.record(name)
    outdated = {name: reason for name in recordings.RECORDINGS if (reason := recordings.stale(name))}
    if args.check and outdated:
        for name, reason in outdated.items():
            print(f"{reason} (run python docs/generate.py --record {name})", file=sys.stderr)
        return 1
    stale = []
    for relative, blocks in BLOCKS.items():
        path = ROOT / relative
        text = path.read_text()
        fresh = render(text, blocks)
        if fresh != text:
            stale.append(relative)
            if not args.check:
                path.write_text(fresh)
    if args.check and stale:
        print(f"out of date: {', '.join(stale)} (run python docs/generate.py)", file=sys.stderr)
        return 1
    print(("stale: " if args.check else "updated: ") + (", ".join(stale) or "none"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
