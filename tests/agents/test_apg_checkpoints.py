"""APG's crash-safe checkpoints: a run killed between batches continues from its last batch to the
same parameters, to the bit, as the uninterrupted run; a checkpoint of other settings is refused."""

from __future__ import annotations

import json

import pytest
import torch

from agents import apg

#: Two windows of two periods per episode on a coarse mesh: three batches are six updates.
SMALL = {"env_kwargs": {"max_episode_steps": 4, "n_elements": 10}, "batch": 2, "window": 2, "hidden": (8,)}
UPDATES = 6


def _train(iterations: int, checkpoints=None, **changes):
    return apg.train("RiserVessel3DRandom-v1", iterations, **{**SMALL, **changes}, checkpoints=checkpoints, log=print)


def _same(first, second) -> None:
    for (name, a), (_, b) in zip(first.state_dict().items(), second.state_dict().items(), strict=True):
        assert torch.equal(a, b), name


def test_a_run_killed_between_batches_resumes_to_the_uninterrupted_parameters(tmp_path, monkeypatch):
    whole, whole_curve = _train(UPDATES)
    episodes, batches = apg._episodes, []

    def killed_at_the_third_batch(*args):
        batches.append(args)
        if len(batches) == 3:
            raise KeyboardInterrupt  # what a kill leaves: the checkpoints of the first two batches
        return episodes(*args)

    monkeypatch.setattr(apg, "_episodes", killed_at_the_third_batch)
    with pytest.raises(KeyboardInterrupt):
        _train(UPDATES, tmp_path / "checkpoints")
    monkeypatch.setattr(apg, "_episodes", episodes)
    assert sorted(p.name for p in (tmp_path / "checkpoints").iterdir()) == ["step_000000000002", "step_000000000004"]
    resumed, curve = _train(UPDATES, tmp_path / "checkpoints")
    _same(resumed, whole)
    assert [c["window_cost_per_step"] for c in curve] == [c["window_cost_per_step"] for c in whole_curve]
    assert [c["iteration"] for c in curve] == list(range(UPDATES))


def test_a_larger_budget_continues_a_finished_run_and_other_settings_are_refused(tmp_path):
    _train(4, tmp_path / "c")
    longer, _ = _train(UPDATES, tmp_path / "c")
    _same(longer, _train(UPDATES)[0])
    with pytest.raises(ValueError, match=r"written with other settings \(lr=0.001; this run has lr=0.01\)"):
        _train(UPDATES, tmp_path / "c", lr=1e-2)


def test_the_command_resumes_a_run_and_refuses_other_settings_in_one_line(tmp_path, capsys):
    """``python -m agents.apg`` keeps its checkpoints in ``--out``; the same command continues."""
    out = tmp_path / "run"
    argv = ["--env", "RiserVessel3D-v1", "--iterations", "2", "--batch", "1", "--window", "2",
            "--env-kwargs", json.dumps(SMALL["env_kwargs"]), "--out", str(out)]  # fmt: skip
    apg.main(argv)
    assert (out / "checkpoints" / "step_000000000002").is_dir()
    assert json.loads((out / "apg.json").read_text())["env_kwargs"] == SMALL["env_kwargs"]
    capsys.readouterr()
    apg.main([*argv[:3], "4", *argv[4:]])
    assert "resuming from iteration 2" in capsys.readouterr().out
    assert len(json.loads((out / "curve.json").read_text())) == 4
    with pytest.raises(SystemExit) as exit_:
        apg.main([*argv, "--lr", "0.01"])
    error = capsys.readouterr().err
    assert exit_.value.code == 2 and error.count("\n") == 1 and "other settings" in error
