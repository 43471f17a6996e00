"""Command outputs that the docs quote (speed figures, the main job's output), recorded by running
the command, never typed by hand:

    python docs/generate.py --record envs        # run benchmarks/envs.py, store its output, update the docs
    python docs/generate.py --record all         # every recording (about 10 minutes on 2 cores)

A recording is ``docs/recordings/<name>.json``: the command, what it printed, when and on what
machine (cores, load average at the start), and a fingerprint of the code it measured: the
source files it depends on, parsed, with docstrings and comments dropped. ``python
docs/generate.py --check`` (run by ``tests/project/test_docs.py``) fails when a page's block
differs from its recording, or when the code a recording measured has changed since (the figure
is stale: record it again). Timings are the machine's of the day and noisy; the recording says
which machine and how loaded it was, so a reader can judge.
"""

from __future__ import annotations

import ast
import datetime
import hashlib
import json
import os
import platform
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DIRECTORY = ROOT / "docs" / "recordings"


def readme_main_job() -> tuple[tuple[str, ...], ...]:
    """The ``python ...`` steps of the README's first command (the main job), as argv lists."""
    block = re.search(r"```bash\n(.*?)\n```", (ROOT / "README.md").read_text(), re.S).group(1)
    steps = [shlex.split(step.strip()) for step in block.split("&&")]
    return tuple(tuple(step) for step in steps if step[0] == "python" and step[1].endswith(".py"))


@dataclass(frozen=True)
class Recording:
    """A command whose output a page quotes.

    Args:
        commands: argv lists run in order from the checkout's root (``python`` is this interpreter).
        sources: files or folders (relative to the root) whose code decides the output; a change
            to their code makes the recording stale.
        doc: the page holding its block ``<!-- generated:recording-<name> -->``.
    """

    commands: tuple[tuple[str, ...], ...]
    sources: tuple[str, ...]
    doc: str


RECORDINGS = {
    "quick": Recording(
        readme_main_job(),
        ("riser_gym", "baselines", "agents", "train.py", "evaluate.py"),
        "docs/training.md",
    ),
    "envs": Recording((("python", "benchmarks/envs.py"),), ("riser_gym", "benchmarks/envs.py"), "docs/environments.md"),
    "simulator": Recording(
        (("python", "benchmarks/simulator.py"),), ("riser_gym", "benchmarks/simulator.py"), "docs/simulator.md"
    ),
    "controllers": Recording(
        (("python", "benchmarks/controllers.py"),),
        ("riser_gym", "baselines", "agents", "benchmarks/controllers.py"),
        "docs/baselines.md",
    ),
    "evaluation": Recording(
        (("python", "benchmarks/evaluation.py"),),
        ("riser_gym", "baselines", "agents", "benchmarks/evaluation.py"),
        "docs/baselines.md",
    ),
    "training": Recording(
        (
            (
                "python",
                "benchmarks/training.py",
                "--recipe",
                "--algos",
                "ppo",
                "sac",
                "td3",
                "--baseline",
                "--steps",
                "32768",
            ),
        ),
        ("riser_gym", "agents", "benchmarks/training.py"),
        "docs/training.md",
    ),
    "training_sbx": Recording(
        (
            (
                "python",
                "benchmarks/training.py",
                "--recipe",
                "--algos",
                "sac",
                "sbx_sac",
                "sbx_tqc",
                "sbx_crossq",
                "--steps",
                "32768",
                "--repeats",
                "2",
            ),
        ),
        ("riser_gym", "agents", "benchmarks/training.py"),
        "docs/training.md",
    ),
}


def _code_of(path: Path) -> bytes:
    """What in a file decides behaviour: a Python file's syntax tree without docstrings (comments are
    not in the tree), any other file's bytes."""
    if path.suffix != ".py":
        return path.read_bytes()
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            if isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, include_attributes=False).encode()


def fingerprint(sources: tuple[str, ...]) -> str:
    """sha256 over the code of every file under ``sources`` (``.py``, ``.yml``), in path order."""
    digest = hashlib.sha256()
    for source in sources:
        base = ROOT / source
        files = [base] if base.is_file() else sorted(p for p in base.rglob("*") if p.suffix in (".py", ".yml"))
        for path in files:
            if "__pycache__" in path.parts:
                continue
            digest.update(str(path.relative_to(ROOT)).encode() + b"\0" + _code_of(path) + b"\0")
    return digest.hexdigest()


#: A line of a progress bar (SB3's rich bar, tqdm): timing noise, not output.
PROGRESS_BAR = re.compile(r"[━█▏▎▍▌▋▊▉]+.*\bit/s\b")


def _clean(text: str) -> str:
    """Printed text as a page shows it: progress bars, their carriage-return frames and colour codes dropped."""
    text = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", text)
    lines = [line.rsplit("\r", 1)[-1].rstrip() for line in text.splitlines()]
    return "\n".join(line for line in lines if line and not PROGRESS_BAR.search(line))


def record(name: str) -> dict:
    """Run recording ``name``'s commands and write ``docs/recordings/<name>.json``."""
    recording = RECORDINGS[name]
    started = datetime.datetime.now(datetime.timezone.utc)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    outputs = []
    for command in recording.commands:
        argv = [sys.executable if command[0] == "python" else command[0], *command[1:]]
        done = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, env=dict(os.environ, COLUMNS="100"))
        if done.returncode != 0:
            raise RuntimeError(
                f"recording {name}: {shlex.join(command)} exited {done.returncode}:\n{done.stderr[-3000:]}"
            )
        outputs.append(f"$ {shlex.join(command)}\n{_clean(done.stdout)}")
    result = {
        "commands": [list(c) for c in recording.commands],
        "output": "\n\n".join(outputs),
        "recorded": started.strftime("%Y-%m-%d %H:%M UTC"),
        "seconds": round((datetime.datetime.now(datetime.timezone.utc) - started).total_seconds()),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, load average {load:.1f} at the start"
        if load is not None
        else f"{platform.machine()}, {os.cpu_count()} cores",
        "fingerprint": fingerprint(recording.sources),
    }
    DIRECTORY.mkdir(exist_ok=True)
    (DIRECTORY / f"{name}.json").write_text(json.dumps(result, indent=1) + "\n")
    return result


def load(name: str) -> dict:
    path = DIRECTORY / f"{name}.json"
    if not path.is_file():
        raise FileNotFoundError(f"no recording {name!r}: run python docs/generate.py --record {name}")
    return json.loads(path.read_text())


def stale(name: str) -> str | None:
    """Why recording ``name`` no longer describes the code (``None``: it does)."""
    recording = RECORDINGS[name]
    if not (DIRECTORY / f"{name}.json").is_file():
        return f"recording {name}: docs/recordings/{name}.json is missing"
    recorded = load(name)
    if recorded["commands"] != [list(c) for c in recording.commands]:
        return f"recording {name}: its commands are not the ones it is defined by"
    if recorded["fingerprint"] != fingerprint(recording.sources):
        return f"recording {name}: the code of {', '.join(recording.sources)} changed since it was recorded"
    return None


def block(name: str) -> str:
    """The Markdown a page shows for recording ``name`` (a line saying how to make it while it is
    missing; ``--check`` fails on a missing recording all the same)."""
    if not (DIRECTORY / f"{name}.json").is_file():
        return f"(Not recorded yet: `python docs/generate.py --record {name}`.)"
    recorded = load(name)
    return (
        f"Recorded {recorded['recorded']} ({recorded['machine']}; {recorded['seconds']} s in all) by "
        f"`python docs/generate.py --record {name}`, which runs the command and writes this block:\n\n"
        f"```text\n{recorded['output']}\n```"
    )
