"""The one trainer entry, ``bash results/train.sh <family> <env> <seed> ...`` (results/train.py),
driven by the trainers of results/experiments.yaml: it builds the commands and run directories
the per-family scripts it replaced built (written out below from those scripts:
results/scratch_ppo.sh, scratch_offpolicy.sh, residual_ppo.sh, residual_offpolicy.sh,
suite_train.sh, and the manifest's inline train.py / agents.apg commands), resumes a run that
exists, copies the model where the manifest finds it, and refuses bad input in one line. Nothing
here trains."""

from __future__ import annotations

import shlex
import subprocess
import sys

import pytest

from results import train
from results.manifest import ROOT, load

# (family, env, the command the old script ran for seed 0 on a fresh run directory)
OLD_COMMANDS = [
    # RAMP=1 bash results/scratch_ppo.sh {env} {seed}
    (
        "ppo_scratch",
        "RiserVessel3D-v1",
        "python train.py --algo ppo --no-residual --env RiserVessel3D-v1 --recipe --timesteps 200000 --eval-freq 25000 "
        "--eval-episodes 4 --checkpoint-freq 50000 --seed 0 --action-repeat 10 --hp gamma=0.99 --action-ramp "
        "--action-scale 1 --history 1 --out runs/scratch_ppo/RiserVessel3D-v1_ppo_scratch_ramp_s0 --no-progress",
    ),
    # RAMP=0 bash results/scratch_ppo.sh {env} {seed}
    (
        "ppo_scratch_hold",
        "RiserVessel3DRandom-v1",
        "python train.py --algo ppo --no-residual --env RiserVessel3DRandom-v1 --recipe --timesteps 200000 "
        "--eval-freq 25000 --eval-episodes 4 --checkpoint-freq 50000 --seed 0 --action-repeat 10 --hp gamma=0.99 "
        "--no-action-ramp --action-scale 1 --history 1 "
        "--out runs/scratch_ppo/RiserVessel3DRandom-v1_ppo_scratch_hold_s0 --no-progress",
    ),
    # bash results/scratch_offpolicy.sh td3 {env} {seed}
    (
        "td3_scratch",
        "RiserVessel3D-v1",
        "python train.py --algo td3 --no-residual --env RiserVessel3D-v1 --recipe --eval-freq 5000 --eval-episodes 4 "
        "--checkpoint-freq 10000 --seed 0 --out runs/scratch_offpolicy/RiserVessel3D-v1_td3_scratch_s0 --no-progress",
    ),
    # HP="gamma=0.99 gae_lambda=0.95" bash results/residual_ppo.sh {env} {seed}
    (
        "ppo_residual_recipe_2M",
        "RiserVessel3D-v1",
        "python train.py --algo ppo --residual --base adaptive --env RiserVessel3D-v1 --recipe --eval-freq 100000 "
        "--eval-episodes 4 --checkpoint-freq 100000 --seed 0 --hp gamma=0.99 gae_lambda=0.95 "
        "--out runs/residual_ppo/RiserVessel3D-v1_ppo_residual_adaptive_gamma0.99_gae_lambda0.95_s0 --no-progress",
    ),
    # bash results/residual_ppo.sh {env} {seed} (the same family's random-task entry)
    (
        "ppo_residual_recipe_2M",
        "RiserVessel3DRandom-v1",
        "python train.py --algo ppo --residual --base adaptive --env RiserVessel3DRandom-v1 --recipe "
        "--eval-freq 100000 --eval-episodes 4 --checkpoint-freq 100000 --seed 0 "
        "--out runs/residual_ppo/RiserVessel3DRandom-v1_ppo_residual_adaptive_s0 --no-progress",
    ),
    # STEPS=1000000 HP="gamma=0.99 gae_lambda=0.95" bash results/residual_ppo.sh {env} {seed}
    (
        "ppo_residual_recipe_1M",
        "RiserVessel3D-v1",
        "python train.py --algo ppo --residual --base adaptive --env RiserVessel3D-v1 --recipe --eval-freq 100000 "
        "--eval-episodes 4 --checkpoint-freq 100000 --seed 0 --timesteps 1000000 --hp gamma=0.99 gae_lambda=0.95 "
        "--out runs/residual_ppo/RiserVessel3D-v1_ppo_residual_adaptive_steps1000000_gamma0.99_gae_lambda0.95_s0 "
        "--no-progress",
    ),
    # BASE=pd HP="gamma=0.99 gae_lambda=0.95" bash results/residual_ppo.sh {env} {seed}
    (
        "ppo_residual_recipe_2M_on_pd",
        "RiserVessel3DRandom-v1",
        "python train.py --algo ppo --residual --base pd --env RiserVessel3DRandom-v1 --recipe --eval-freq 100000 "
        "--eval-episodes 4 --checkpoint-freq 100000 --seed 0 --hp gamma=0.99 gae_lambda=0.95 "
        "--out runs/residual_ppo/RiserVessel3DRandom-v1_ppo_residual_pd_gamma0.99_gae_lambda0.95_s0 --no-progress",
    ),
    # BASE=pd bash results/residual_offpolicy.sh sac {env} {seed}
    (
        "sac_residual_recipe_on_pd",
        "RiserVessel3D-v1",
        "python train.py --algo sac --residual --base pd --env RiserVessel3D-v1 --recipe --eval-freq 20000 "
        "--eval-episodes 4 --checkpoint-freq 20000 --seed 0 "
        "--out runs/residual_offpolicy/RiserVessel3D-v1_sac_residual_pd_s0 --no-progress",
    ),
    # the manifest's inline command
    (
        "ppo_lstm_scratch",
        "RiserVessel3DRandom-v1",
        "python train.py --algo ppo_lstm --no-residual --env RiserVessel3DRandom-v1 --recipe --eval-freq 25000 "
        "--eval-episodes 4 --checkpoint-freq 25000 --seed 0 "
        "--out runs/ppo_lstm/RiserVessel3DRandom-v1_ppo_lstm_scratch_s0 --no-progress",
    ),
    # the manifest's inline command
    (
        "apg_residual_on_pd_w200",
        "RiserVessel3DRandom-v1",
        "python -m agents.apg --env RiserVessel3DRandom-v1 --seed 0 --iterations 150 --window 200 --residual-alpha 0.5 "
        "--base pd --out runs/apg/RiserVessel3DRandom-v1_apg_residual_on_pd_w200_s0",
    ),
    # bash results/suite_train.sh ppo_scratch {env} {seed}: STEPS 1000000 -> 100000 decisions
    (
        "suite_ppo_scratch",
        "RiserVIVHard-v1",
        "python train.py --algo ppo --no-residual --env RiserVIVHard-v1 --recipe --timesteps 100000 --action-ramp "
        "--eval-freq 25000 --eval-episodes 4 --checkpoint-freq 25000 --seed 0 "
        "--out runs/suite/RiserVIVHard-v1_suite_ppo_scratch_s0 --no-progress",
    ),
    # STEPS=16000000 bash results/suite_train.sh ppo_scratch {env} {seed}: the name gains _16m
    (
        "suite_ppo_scratch_16m",
        "RiserSensorFaultsHard-v1",
        "python train.py --algo ppo --no-residual --env RiserSensorFaultsHard-v1 --recipe --timesteps 1600000 "
        "--action-ramp --eval-freq 25000 --eval-episodes 4 --checkpoint-freq 25000 --seed 0 "
        "--out runs/suite/RiserSensorFaultsHard-v1_suite_ppo_scratch_16m_s0 --no-progress",
    ),
    # STEPS=4000000 bash results/suite_train.sh ppo_scratch_history {env} {seed}
    (
        "suite_ppo_scratch_history_4m",
        "RiserActuatorHard-v1",
        "python train.py --algo ppo --no-residual --env RiserActuatorHard-v1 --recipe --timesteps 400000 --action-ramp "
        "--previous-action --history 4 --eval-freq 25000 --eval-episodes 4 --checkpoint-freq 25000 --seed 0 "
        "--out runs/suite/RiserActuatorHard-v1_suite_ppo_scratch_history_4m_s0 --no-progress",
    ),
    # bash results/suite_train.sh sac_scratch_nosde {env} {seed}
    (
        "suite_sac_scratch_nosde",
        "RiserSensorFaultsHard-v1",
        "python train.py --algo sac --no-residual --env RiserSensorFaultsHard-v1 --recipe --timesteps 100000 "
        "--hp use_sde=False --eval-freq 5000 --eval-episodes 4 --checkpoint-freq 10000 --seed 0 "
        "--out runs/suite/RiserSensorFaultsHard-v1_suite_sac_scratch_nosde_s0 --no-progress",
    ),
    # bash results/suite_train.sh ppo_residual_lqg_actuator {env} {seed}
    (
        "suite_ppo_residual_lqg_actuator",
        "RiserActuatorHard-v1",
        "python train.py --algo ppo --residual --base lqg_actuator --env RiserActuatorHard-v1 --recipe "
        "--timesteps 1000000 --eval-freq 100000 --eval-episodes 4 --checkpoint-freq 100000 --seed 0 "
        "--out runs/suite/RiserActuatorHard-v1_suite_ppo_residual_lqg_actuator_s0 --no-progress",
    ),
    # bash results/suite_train.sh apg {env} {seed}: ceil(1000000 / (64 x 50)) updates
    (
        "suite_apg",
        "RiserVIVHard-v1",
        "python -m agents.apg --env RiserVIVHard-v1 --seed 0 --batch 64 --window 50 --iterations 313 "
        "--out runs/suite/RiserVIVHard-v1_suite_apg_s0",
    ),
    # bash results/suite_train.sh apg_w200 {env} {seed}: ceil(1000000 / (64 x 200)) updates
    (
        "suite_apg_w200",
        "RiserActuatorHard-v1",
        "python -m agents.apg --env RiserActuatorHard-v1 --seed 0 --batch 64 --window 200 --iterations 79 "
        "--out runs/suite/RiserActuatorHard-v1_suite_apg_w200_s0",
    ),
]


@pytest.mark.parametrize(("family", "env_id", "command"), OLD_COMMANDS, ids=[f"{f}-{e}" for f, e, _ in OLD_COMMANDS])
def test_the_dry_run_prints_the_old_scripts_commands(tmp_path, capsys, family, env_id, command):
    train.main([family, env_id, "0", "3", "--dry-run"], root=tmp_path)  # no run directory exists under tmp_path
    lines = capsys.readouterr().out.splitlines()
    commands = [line for line in lines if not line.startswith("#")]
    assert commands == [command, command.replace("--seed 0", "--seed 3").replace("_s0", "_s3")]
    model = f"results/models/{env_id}_{family}_s0/"
    assert lines[1].startswith("# then copy ") and lines[1].endswith(f" to {model}")
    assert not any(tmp_path.iterdir())  # a dry run writes nothing


def test_every_trainer_family_builds_one_command_per_seed_with_its_own_run_directory():
    manifest = load()
    runs = set()
    for key, family in manifest.families.items():
        for env_id, recipe in family.recipes.items():
            for seed in family.envs[env_id]:
                words = recipe.command(env_id, seed)
                out = words[words.index("--out") + 1]
                assert out == recipe.run_dir(env_id, seed) and f"_s{seed}" in out and env_id in out, key
                assert words[words.index("--seed") + 1] == str(seed) and words[words.index("--env") + 1] == env_id
                assert not any("{" in w for w in words), (key, words)
                runs.add(out)
    assert len(runs) == sum(len(f.envs[e]) for f in manifest.families.values() for e in f.recipes)  # none shared


def _fake_run(root, run, files):
    (root / run).mkdir(parents=True)
    for name in files:
        (root / run / name).write_text(name)


def test_a_run_that_exists_is_resumed_and_its_model_copied(tmp_path, monkeypatch):
    manifest = load()
    run = "runs/scratch_ppo/RiserVessel3DRandom-v1_ppo_scratch_ramp_s1"
    _fake_run(
        tmp_path, run, ["config.json", "best_model.zip", "evaluations.json", "summary.json", "best_vecnormalize.pkl"]
    )
    (step,) = train.plan(manifest.families["ppo_scratch"], "RiserVessel3DRandom-v1", [1], root=tmp_path)
    assert step.command == ["python", "train.py", "--resume", run, "--no-progress"]  # as the old scripts resumed
    ran = []
    monkeypatch.setattr(train.subprocess, "run", lambda command, cwd, check: ran.append((command, cwd)))
    train.execute(step, root=tmp_path)
    assert ran == [([sys.executable, "train.py", "--resume", run, "--no-progress"], tmp_path)]
    model = tmp_path / "results" / "models" / "RiserVessel3DRandom-v1_ppo_scratch_s1"
    assert sorted(p.name for p in model.iterdir()) == sorted(
        ["config.json", "best_model.zip", "evaluations.json", "summary.json", "best_vecnormalize.pkl"]
    )
    assert (model / "best_model.zip").read_text() == "best_model.zip"


def test_a_finished_apg_run_is_kept_and_copied_and_a_missing_file_stops_the_copy(tmp_path, monkeypatch):
    manifest = load()
    run = "runs/suite/RiserHeaveHard-v1_suite_apg_s0"
    _fake_run(tmp_path, run, ["apg.pt", "apg.json", "curve.json"])
    (step,) = train.plan(manifest.families["suite_apg"], "RiserHeaveHard-v1", [0], root=tmp_path)
    assert step.command is None
    monkeypatch.setattr(train.subprocess, "run", lambda *a, **k: pytest.fail("a finished APG run is not rerun"))
    train.execute(step, root=tmp_path)
    model = tmp_path / "results" / "models" / "RiserHeaveHard-v1_suite_apg_s0"
    assert sorted(p.name for p in model.iterdir()) == ["apg.json", "apg.pt", "curve.json"]
    (tmp_path / run / "curve.json").unlink()
    with pytest.raises(FileNotFoundError):
        train.execute(step, root=tmp_path)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["bogus", "RiserVessel3D-v1", "0"], "family must be one of ppo_scratch, ppo_scratch_hold"),
        (["ppo_scratch", "RiserVIVHard-v1", "0"], "env must be one of RiserVessel3D-v1, RiserVessel3DRandom-v1"),
        (["ppo_scratch", "RiserVessel3D-v1", "0", "one"], "seed must be a whole number >= 0; got 'one'"),
        (
            ["sac_scratch_unbounded", "RiserVessel3D-v1", "0"],
            "no trainer; it was trained by the recorded `git checkout",
        ),
    ],
)
def test_the_entry_refuses_bad_input_in_one_line_before_any_work(tmp_path, argv, message):
    result = subprocess.run(
        ["bash", str(ROOT / "results" / "train.sh"), *argv],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 2 and result.stdout == ""
    assert len(result.stderr.splitlines()) == 1 and message in result.stderr, result.stderr
    assert not any(tmp_path.iterdir())


def test_the_shell_entry_prints_what_the_module_plans():
    """``bash results/train.sh`` from any directory is ``python -m results.train`` in the repository."""
    result = subprocess.run(
        ["bash", "train.sh", "suite_apg_w200", "RiserHeaveHard-v1", "0", "--dry-run"],
        cwd=ROOT / "results",
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    (step,) = train.plan(load().families["suite_apg_w200"], "RiserHeaveHard-v1", [0])
    assert result.stdout.splitlines() == train.describe(step)


def test_the_manifest_rejects_a_recipe_it_cannot_fill(tmp_path):
    from results.manifest import load as load_manifest

    text = (ROOT / "results" / "experiments.yaml").read_text()
    bad = tmp_path / "experiments.yaml"
    cases = {
        "train: {trainer: scratch_offpolicy, algo: td3}": (
            "train: {trainer: scratch_offpolicy, algo: td3, gamma: 0.9}",
            "trainer scratch_offpolicy takes the fields \\['algo'\\], got \\['algo', 'gamma'\\]",
        ),
        "train: {trainer: apg, iterations: 400}": ("train: {trainer: nosuch}", "trainer must be one of"),
        "    program: agents.apg\n    runs: runs/apg\n": (
            "    program: apg.py\n    runs: runs/apg\n",
            "program must be one of",
        ),
    }
    for old, (new, message) in cases.items():
        assert text.count(old) == 1, old
        bad.write_text(text.replace(old, new))
        with pytest.raises(ValueError, match=message):
            load_manifest(bad)


def test_reproduce_names_the_one_entry_for_each_trainer_family():
    from results import reproduce

    manifest = load()
    assert reproduce.train_commands(manifest, "ppo_scratch") == [
        "bash results/train.sh ppo_scratch RiserVessel3D-v1 0 1 2 3 4",
        "bash results/train.sh ppo_scratch RiserVessel3DRandom-v1 0 1 2 3 4",
    ]
    assert reproduce.train_commands(manifest, "suite_apg_w200") == [
        "bash results/train.sh suite_apg_w200 RiserActuatorHard-v1 0 1 2",
        "bash results/train.sh suite_apg_w200 RiserHeaveHard-v1 0",
    ]
    history = reproduce.train_commands(manifest, "sac_scratch_unbounded")
    assert history[0] == "git checkout a0a8f3f && STEPS=30000 bash results/scratch_offpolicy.sh sac RiserVessel3D-v1 0"
    assert shlex.split(history[-1])[-2:] == ["RiserVessel3DRandom-v1", "0"]
