"""The project as users install it: a non-editable install (a built wheel's files, nothing
from the checkout) has the console scripts, and ``riser-sweep`` runs the tiny sweep from a
directory outside the checkout; the env package works without torch or SB3."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_a_non_editable_install_runs_the_tiny_sweep(tmp_path):
    pytest.importorskip("ray")
    pytest.importorskip("yaml")
    source = tmp_path / "source"  # what a source distribution holds; the build writes there, not in the checkout
    source.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, source / name)
    for package in ("riser_gym", "baselines", "agents"):
        shutil.copytree(ROOT / package, source / package, ignore=shutil.ignore_patterns("__pycache__"))
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(source)],
        check=True,
        cwd=tmp_path,
    )
    assert (target / "bin" / "riser-train").is_file() and (target / "bin" / "riser-evaluate").is_file()
    recipes = sorted(path.name for path in (target / "agents" / "hyperparams").glob("*.yml"))
    assert recipes == [
        "ppo.yml",
        "ppo_lstm.yml",
        "sac.yml",
        "sbx_crossq.yml",
        "sbx_sac.yml",
        "sbx_tqc.yml",
        "td3.yml",
    ]  # package data: train.py --recipe reads them
    env = dict(os.environ, PYTHONPATH=str(target), OMP_NUM_THREADS="1")
    where = subprocess.run(
        [
            sys.executable,
            "-c",
            "import agents, riser_gym, baselines; print(agents.__file__, riser_gym.__file__, baselines.__file__)",
        ],
        cwd=tmp_path,
        env=env,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    assert all(path.startswith(str(target)) for path in where), where  # the installed copy, not the checkout
    spec = tmp_path / "tiny.yaml"
    shutil.copy(ROOT / "sweeps" / "tiny.yaml", spec)
    run = subprocess.run(
        [str(target / "bin" / "riser-sweep"), str(spec), "--out", "sweep", "--num-cpus", "2"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    for trial in ("ppo", "sac"):
        summary = json.loads((tmp_path / "sweep" / trial / "eval" / "summary.json").read_text())
        assert set(summary["policies"]) == {"zero", "pd", "sgn", "adaptive", trial}
        assert json.loads((tmp_path / "sweep" / trial / "summary.json").read_text())["timesteps"] == 256
    help_text = subprocess.run(
        [str(target / "bin" / "riser-train"), "--help"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "--resume" in help_text


def test_the_env_package_and_baselines_need_no_torch_or_sb3():
    code = (
        "import sys\n"
        "for name in ('torch', 'stable_baselines3', 'tensorboard', 'matplotlib'):\n"
        "    sys.modules[name] = None  # any import of them fails\n"
        "import gymnasium as gym, numpy as np, riser_gym\n"
        "from baselines import AdaptiveRobustController, LQGController, PDController\n"
        "env = gym.make('RiserVessel3DRandom-v1')\n"
        "obs, _ = env.reset(seed=0)\n"
        "law = AdaptiveRobustController.from_env(env)\n"
        "for _ in range(20):\n"
        "    obs, reward, terminated, truncated, info = env.step(law.predict(obs[None])[0][0])\n"
        "vec = gym.make_vec('RiserVessel3D-v1', num_envs=3)\n"
        "vec.reset(seed=0)\n"
        "vec.step(np.zeros((3, 3), dtype=np.float32))\n"
        "print('ok', np.isfinite(reward))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.strip() == "ok True"


def _extra_modules_of_pyproject_by_requirement() -> dict[str, list[set[str]]]:
    """``{extra: [top-level modules of each requirement]}`` of pyproject.toml's optional dependencies,
    through the installed distributions' own file lists (``importlib.metadata.packages_distributions``)."""
    import importlib.metadata
    import re

    import tomllib

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    modules_of: dict[str, set[str]] = {}
    for module, dists in importlib.metadata.packages_distributions().items():
        for dist in dists:
            modules_of.setdefault(re.sub(r"[-_.]+", "-", dist).lower(), set()).add(module)
    found = {}
    for extra, requirements in extras.items():
        found[extra] = []
        for requirement in requirements:
            name = re.sub(r"[-_.]+", "-", re.match(r"[A-Za-z0-9_.-]+", requirement).group()).lower()
            assert name in modules_of, f"[{extra}]: {name} is not installed here"
            found[extra].append({m for m in modules_of[name] if not m.startswith("_")})
    return found


def test_the_extras_table_names_every_extra_of_pyproject():
    from riser_gym.extras import EXTRAS

    by_requirement = _extra_modules_of_pyproject_by_requirement()
    found = {extra: set().union(*modules) for extra, modules in by_requirement.items()}
    assert set(EXTRAS) == set(found)
    for extra, modules in EXTRAS.items():
        # each module the table checks is one that the extra installs, and each requirement of the extra is checked
        assert set(modules) <= found[extra], (extra, set(modules) - found[extra])
        # and every distribution of the extra has at least one of its modules checked
        for dist_modules in by_requirement[extra]:
            assert set(modules) & dist_modules, (extra, dist_modules)


BLOCKED = (
    "import sys\n"
    "for name in {blocked!r}:\n"
    "    sys.modules[name] = None  # as if the extra were not installed: imports and find_spec fail\n"
    "sys.argv[0] = {program!r}\n"
    "from {module} import main\n"
    "main({argv!r})\n"
)


@pytest.mark.parametrize(
    ("program", "module", "argv", "blocked", "extra"),
    [
        ("train.py", "agents.cli.train", ["--out", "run", "--timesteps", "256"], ("stable_baselines3",), "rl"),
        ("train.py", "agents.cli.train", ["--out", "run"], ("tensorboard",), "rl"),
        ("evaluate.py", "agents.cli.evaluate", ["--policies", "zero", "adaptive", "--out", "eval"], ("torch",), "rl"),
        (
            "sweep.py",
            "agents.cli.sweep",
            [str(ROOT / "sweeps" / "tiny.yaml"), "--out", "sweep"],
            ("ray",),
            "distributed",
        ),
    ],
)
def test_an_entry_point_without_its_extra_says_which_in_one_line_and_writes_nothing(
    tmp_path, program, module, argv, blocked, extra
):
    code = BLOCKED.format(blocked=blocked, program=program, module=module, argv=argv)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 2, done.stderr[-2000:]
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr[-2000:]
    assert lines[0].startswith(f"{program}: error: ") and f"riser-gym[{extra}]" in lines[0], lines[0]
    assert blocked[0] in lines[0]
    assert list(tmp_path.iterdir()) == [], sorted(p.name for p in tmp_path.rglob("*"))


def test_render_without_matplotlib_names_the_render_extra():
    code = (
        "import sys\n"
        "sys.modules['matplotlib'] = None\n"
        "import gymnasium as gym, riser_gym\n"
        "from riser_gym.extras import MissingExtra\n"
        "env = gym.make('RiserVessel3D-v1', render_mode='rgb_array')\n"
        "env.reset(seed=0)\n"
        "try:\n"
        "    env.render()\n"
        "except MissingExtra as error:\n"
        "    print(error)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "render() needs the [render] extra (missing: matplotlib)" in done.stdout, done.stdout
