"""The docs agree with the code: generated blocks are up to date, every relative link resolves,
every default the prose quotes is the code's, and the README stays short."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = sorted([ROOT / "README.md", ROOT / "CHANGELOG.md", ROOT / "results" / "README.md", *ROOT.glob("docs/*.md")])
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def test_generated_blocks_are_up_to_date():
    done = subprocess.run([sys.executable, "docs/generate.py", "--check"], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_resolves(page):
    broken = []
    for target in LINK.findall(page.read_text()):
        if re.match(r"^[a-z]+://|^mailto:|^#", target):
            continue
        path = (page.parent / target.split("#", 1)[0]).resolve()
        if not path.exists():
            broken.append(target)
    assert not broken, f"{page.relative_to(ROOT)}: {broken}"


def _code_defaults() -> dict[str, object]:
    from agents.config import ALGORITHMS
    from riser_gym.envs.task import TaskConfig

    defaults = {}
    for cls in (TaskConfig, *ALGORITHMS.values()):
        for field in dataclasses.fields(cls):
            if field.default is not dataclasses.MISSING and isinstance(field.default, (int, float, str)):
                defaults.setdefault(field.name, set()).add(field.default)
    return defaults


def _flag_defaults() -> dict[str, object]:
    from agents.cli.train import build_parser

    return {flag: action.default for action in build_parser()._actions for flag in action.option_strings}


def test_every_quoted_default_is_the_codes():
    """Prose like "`rate_weight = 100`" (a field of TaskConfig or of an algorithm's config) and
    "`--normalize` (off by default)" / "`--timesteps` (default 30000)" must say what the code says."""
    defaults, flags = _code_defaults(), _flag_defaults()
    wrong, checked = [], 0
    for page in PAGES:
        text = page.read_text()
        for name, value in re.findall(r"`(\w+) = (-?[\d.e+-]+)`", text):
            if name in defaults:
                checked += 1
                if not any(isinstance(d, (int, float)) and float(value) == float(d) for d in defaults[name]):
                    wrong.append(f"{page.name}: {name} = {value}, the code has {sorted(defaults[name])}")
        for flag, state in re.findall(r"`(--[\w-]+)` \((on|off) by default\)", text):
            checked += 1
            if flag not in flags or bool(flags[flag]) != (state == "on"):
                wrong.append(f"{page.name}: {flag} {state} by default, the code has {flags.get(flag)!r}")
        for flag, value in re.findall(r"`(--[\w-]+)` \(default:? ([\w.+-]+)\)", text):
            checked += 1
            if flag not in flags or str(flags[flag]) != value:
                wrong.append(f"{page.name}: {flag} default {value}, the code has {flags.get(flag)!r}")
    assert not wrong, wrong
    assert checked >= 5  # the prose does quote defaults: the check is not vacuous


def test_the_readme_is_short_and_has_the_two_commands():
    text = (ROOT / "README.md").read_text()
    assert len(text) <= 10_000, len(text)
    commands = re.findall(r"```bash\n(.*?)\n```", text, re.S)
    assert len(commands) == 2
    main_job = commands[0]
    assert main_job.startswith("python3 -m venv .venv") and "train.py" in main_job and "evaluate.py" in main_job
    assert commands[1].endswith("python -m pytest -q")
    ci = (ROOT / ".ci" / "run").read_text()
    assert "python -m pytest -q" in ci  # CI runs the README's test command
    extras = re.findall(r'pip install[^\n]*?-e "\.\[([\w,]+)\]"', commands[1] + "\n" + ci)
    assert len(extras) == 2 and extras[0] == extras[1], extras  # ... after installing the same extras


def test_a_recording_goes_stale_when_the_code_it_measured_changes(tmp_path, monkeypatch):
    """docs/recordings.py's fingerprint: a docstring or comment changes nothing, a line of code does."""
    sys.path.insert(0, str(ROOT / "docs"))
    try:
        import recordings
    finally:
        sys.path.remove(str(ROOT / "docs"))
    monkeypatch.setattr(recordings, "ROOT", tmp_path)
    module = tmp_path / "pkg" / "step.py"
    module.parent.mkdir()
    module.write_text('"""Steps."""\n\ndef step(x):\n    """One step."""\n    return x + 1  # the increment\n')
    before = recordings.fingerprint(("pkg",))
    module.write_text('"""Steps, reworded."""\n\ndef step(x):\n    """One step, reworded."""\n    return x + 1\n')
    assert recordings.fingerprint(("pkg",)) == before
    module.write_text('"""Steps."""\n\ndef step(x):\n    """One step."""\n    return x + 2\n')
    assert recordings.fingerprint(("pkg",)) != before
    (tmp_path / "pkg" / "recipe.yml").write_text("gamma: 0.99\n")
    assert recordings.fingerprint(("pkg",)) != before


def test_the_quick_recording_runs_the_readmes_main_job():
    sys.path.insert(0, str(ROOT / "docs"))
    try:
        import recordings
    finally:
        sys.path.remove(str(ROOT / "docs"))
    commands = recordings.RECORDINGS["quick"].commands
    assert [c[1] for c in commands] == ["train.py", "evaluate.py"]
    assert recordings.load("quick")["commands"] == [list(c) for c in commands]
