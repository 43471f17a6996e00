"""The evaluation protocol: which seeds train, which select, which test, and how scores compare.

Every seed of the benchmark falls in exactly one of three disjoint ranges, so a test score is
never measured on an episode that training or model selection could have seen:

* **training**, ``[0, VALIDATION_SEED)``: the seeds of the training envs (``train.py --seed s``
  seeds its envs ``s, s + 1, ...``) and of the tuning of the model-based baselines
  (``baselines/tune_pd.py``, ``tune_lqg.py``);
* **validation**, ``[VALIDATION_SEED, TEST_SEED)``: the periodic evaluation that picks a
  run's best model (``train.py``'s ``eval_seed``);
* **test**, ``[TEST_SEED, ...)``: the held-out episodes every reported number is computed on,
  ``TEST_EPISODES`` of them by default (``evaluate.py``, the sweeps, ``results/``).

A suite task has two condition sets (:mod:`riser_gym.scenarios`): training and selection run on
its training split, and every reported number is scored on its test split
(:data:`REPORTED_SPLIT`, the default of ``evaluate.py``, the sweeps and ``results/``;
:func:`evaluation_split`). ``train.py`` refuses the test split. The base tasks have one
condition set.

A task's score is its episode cost ``J`` (lower is better). Across tasks, costs are put on one
scale by :func:`normalized_score`, ``(J_zero - J) / (J_zero - J_LQG)``: 0 is doing nothing, 1 is
LQG designed on the nominal linear model, above 1 is better than LQG, below 0 worse than zero
control (where LQG itself is worse than zero control, the scale is their distance and LQG is -1).
The suite's aggregates (interquartile mean, stratified bootstrap intervals,
performance profiles, probability of improvement) are computed on it with rliable
(:mod:`agents.reporting`).

:func:`bound_normalized_score` puts a cost on the scale of what could be won,
``(J_zero - J) / (J_zero - J_clair)``: 0 is doing nothing, 1 the task's clairvoyant bound (the
least cost found by a controller that knows the episode's future, :mod:`results.bounds`). The
bound is at most zero control's cost by construction (zero control is one of the plans it
searches), so the scale never degenerates where a design is worse than doing nothing.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "NORMALIZATION_REFERENCES",
    "REPORTED_SPLIT",
    "TEST_EPISODES",
    "TEST_SEED",
    "VALIDATION_SEED",
    "check_training_split",
    "check_training_seed",
    "evaluation_split",
    "bound_normalized_score",
    "normalized_score",
    "seed_split",
    "test_seeds",
]

#: The first validation seed: training seeds are below it.
VALIDATION_SEED = 10_000
#: The first held-out test seed: validation seeds are below it.
TEST_SEED = 20_000
#: Held-out test episodes per policy and task (seeds ``TEST_SEED .. TEST_SEED + TEST_EPISODES - 1``).
TEST_EPISODES = 20
#: The split of a suite task every reported number is scored on: its held-out conditions.
REPORTED_SPLIT = "test"
#: The baselines whose costs define the normalised score's 0 and 1.
NORMALIZATION_REFERENCES = ("zero", "lqg")


def seed_split(seed: int) -> str:
    """``"train"``, ``"validation"`` or ``"test"``: the range ``seed`` falls in."""
    if seed < 0:
        raise ValueError(f"seeds are non-negative, got {seed}")
    if seed < VALIDATION_SEED:
        return "train"
    return "validation" if seed < TEST_SEED else "test"


def check_training_seed(name: str, seed: int) -> int:
    """``seed`` if it is a training seed, else a ``ValueError`` naming ``name`` and the range."""
    if not 0 <= seed < VALIDATION_SEED:
        raise ValueError(
            f"{name} must be a training seed in [0, {VALIDATION_SEED}) (validation seeds start at "
            f"{VALIDATION_SEED}, test seeds at {TEST_SEED}), got {seed}"
        )
    return seed


def evaluation_split(env_id: str, split: str | None = None) -> str | None:
    """The split an evaluation of ``env_id`` scores: ``split`` if given, else
    :data:`REPORTED_SPLIT`, on a suite task; ``None`` on a base task, which has one condition set
    (a split given for it is refused). A one-line ``ValueError`` for an unknown id or split."""
    from riser_gym.registration import check_task_id, suite_env_ids
    from riser_gym.scenarios import SPLITS

    check_task_id(env_id)
    if split is not None and split not in SPLITS:
        raise ValueError(f"split must be one of {list(SPLITS)}, got {split!r}")
    if env_id not in suite_env_ids():
        if split is not None:
            raise ValueError(f"{env_id} is a base task (one condition set): a split is a suite task's, got {split!r}")
        return None
    return REPORTED_SPLIT if split is None else split


def check_training_split(env_kwargs: dict) -> None:
    """A one-line ``ValueError`` where a training run's task kwargs name the test split: its
    conditions are held out for the reported numbers."""
    if isinstance(env_kwargs, dict) and env_kwargs.get("split") == REPORTED_SPLIT:
        raise ValueError(
            f"split {REPORTED_SPLIT!r} is held out for the reported numbers (evaluate.py scores it); "
            "train and select on the training split (drop split from --env-kwargs)"
        )


def test_seeds(episodes: int = TEST_EPISODES) -> list[int]:
    """The held-out seeds of ``episodes`` test episodes."""
    return list(range(TEST_SEED, TEST_SEED + episodes))


def normalized_score(cost, zero_cost, lqg_cost):
    """``(J_zero - J) / |J_zero - J_LQG|``, elementwise: 0 is zero control, 1 nominal LQG.

    ``zero_cost`` and ``lqg_cost`` are the task's reference costs (means over the same test
    episodes). Where LQG does worse than zero control (a design that ignores a delay can), the
    scale is still their distance and LQG sits at -1: a positive score always means better than
    doing nothing. Equal references give no scale and are refused.
    """
    zero_cost, lqg_cost = float(zero_cost), float(lqg_cost)
    span = abs(zero_cost - lqg_cost)
    if not np.isfinite(span) or span <= 1e-12 * max(abs(zero_cost), 1.0):
        raise ValueError(
            f"the normalised score needs J_zero != J_LQG (finite): J_zero = {zero_cost:.6g}, J_LQG = {lqg_cost:.6g}"
        )
    return (zero_cost - np.asarray(cost, dtype=float)) / span


def bound_normalized_score(cost, zero_cost, clairvoyant_cost):
    """``(J_zero - J) / (J_zero - J_clair)``, elementwise: 0 is zero control, 1 the clairvoyant bound.

    ``zero_cost`` and ``clairvoyant_cost`` are the task's references, scalars (means over the
    same test episodes as ``cost``) or arrays broadcasting against ``cost`` (per episode). No
    causal policy should score above 1 (a score above 1 is a bug in the policy's scoring or in
    the bound); below 0 is worse than doing nothing. A bound at or above zero control's cost is
    refused: zero control is one of the open-loop plans the bound's search starts from or passes,
    so such a bound is wrong, not a scale.
    """
    zero_cost = np.asarray(zero_cost, dtype=float)
    clairvoyant_cost = np.asarray(clairvoyant_cost, dtype=float)
    span = zero_cost - clairvoyant_cost
    small = 1e-12 * np.maximum(np.abs(zero_cost), 1.0)
    if not np.all(np.isfinite(span)) or np.any(span <= small):
        raise ValueError(
            "the bound-normalised score needs J_clair < J_zero (finite): "
            f"J_zero = {np.array2string(zero_cost, precision=6)}, "
            f"J_clair = {np.array2string(clairvoyant_cost, precision=6)}"
        )
    return (zero_cost - np.asarray(cost, dtype=float)) / span
