"""The one table of the model-based baselines: each name ``evaluate.py --policies`` takes, the
controller class it builds and the name the results tables print.

Every list of baseline names in the project reads this table (the residual base laws,
``evaluate.py``, the results manifest), so a new controller is added here once. Only the
standard library: importing the table imports no controller.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

__all__ = [
    "BASELINES",
    "BASELINE_NAMES",
    "DEFAULT_POLICIES",
    "REFERENCE",
    "TASK_BASELINES",
    "scenario_baselines",
    "Baseline",
    "baseline_class",
]


@dataclass(frozen=True)
class Baseline:
    """One model-based controller: ``target`` is ``"module:Class"`` (a ``from_env`` class);
    ``scenario`` names the suite scenario (:mod:`riser_gym.scenarios`) whose model the design
    knows, ``None`` for the designs of every task; ``test_model``: the design reads the env's own
    scenario model, on the test split the test's (what a learned agent never sees; docs/baselines.md)."""

    name: str
    target: str
    label: str
    scenario: str | None = None
    test_model: bool = False

    def load(self) -> type:
        """The controller class (imported on demand)."""
        module, cls = self.target.split(":")
        return getattr(importlib.import_module(module), cls)


#: The paper's adaptive robust law: every score is also reported relative to it.
REFERENCE = "adaptive"

#: The baselines in the order the tables list them.
BASELINES: dict[str, Baseline] = {
    b.name: b
    for b in (
        Baseline("zero", "baselines.classical:ZeroController", "zero control"),
        Baseline("pd", "baselines.classical:PDController", "tuned PD"),
        Baseline("sgn", "baselines.adaptive:SgnAdaptiveController", "sgn law (58)-(61)"),
        Baseline("adaptive", "baselines.adaptive:AdaptiveRobustController", "adaptive law (14)-(21)"),
        Baseline("adaptive_pd", "baselines.adaptive_pd:AdaptivePDController", "adaptive law + tuned PD"),
        Baseline("lqg", "baselines.lqg:LQGController", "LQG (Kalman filter + LQR on the env's cost)"),
        Baseline(
            "lqg_actuator",
            "baselines.aware:LQGActuatorController",
            "LQG on the plant with the env's actuator",
            scenario="actuator",
            test_model=True,
        ),
        Baseline(
            "lqg_actuator_train",
            "baselines.aware:LQGActuatorTrainController",
            "LQG on the plant with the training split's actuator",
            scenario="actuator",
        ),
        Baseline(
            "lqg_faults",
            "baselines.aware:LQGFaultsController",
            "LQG with a sensor-fault-aware Kalman filter",
            scenario="sensor_faults",
        ),
        Baseline(
            "lqg_viv",
            "baselines.aware:LQGVIVController",
            "LQG with the VIV current's drag profile as its static load",
            scenario="viv",
        ),
        Baseline(
            "lqg_wake",
            "baselines.wake_lqg:LQGWakeController",
            "LQG on the linearised coupled wake-structure model, in the current's measured heading",
            scenario="viv",
            test_model=True,
        ),
        Baseline(
            "lqg_vibration",
            "baselines.vibration:LQGVibrationController",
            "LQG with the VIV current's drag, its LQR on the vibration about the mean shape (the v2 VIV cost)",
            scenario="viv",
        ),
        Baseline(
            "lqg_heave",
            "baselines.aware:LQGHeaveController",
            "LQG gain-scheduled on the measured top tension",
            scenario="heave",
            test_model=True,
        ),
        Baseline(
            "lqg_offshore",
            "baselines.offshore:LQGOffshoreController",
            "LQG composed for the offshore family: the actuator's law and the faults' filter on the VIV plant",
            scenario="offshore",
            test_model=True,
        ),
        Baseline(
            "lqg_offshore_train",
            "baselines.offshore:LQGOffshoreTrainController",
            "lqg_offshore on the training split's actuator",
            scenario="offshore",
        ),
        Baseline(
            "adaptive_kf", "baselines.estimated_rates:AdaptiveKFController", "adaptive law on Kalman-filter rates"
        ),
        Baseline("sgn_kf", "baselines.estimated_rates:SgnKFController", "sgn law on Kalman-filter rates"),
        Baseline("pd_kf", "baselines.estimated_rates:PDKFController", "tuned PD on Kalman-filter rates"),
    )
}

#: What ``evaluate.py`` and a sweep's evaluation score when no policy is given.
DEFAULT_POLICIES: tuple[str, ...] = ("zero", "pd", "sgn", "adaptive")

#: The designs of every task (no scenario), in table order: what the base tasks' results score.
TASK_BASELINES: tuple[str, ...] = tuple(name for name, b in BASELINES.items() if b.scenario is None)


def scenario_baselines(scenario: str) -> tuple[str, ...]:
    """The designs that know ``scenario``'s model."""
    return tuple(name for name, b in BASELINES.items() if b.scenario == scenario)


#: The names, in table order.
BASELINE_NAMES: tuple[str, ...] = tuple(BASELINES)


def baseline_class(name: str) -> type:
    """The controller class of the baseline ``name`` (``ValueError`` for an unknown name)."""
    if name not in BASELINES:
        raise ValueError(f"base must be one of {sorted(BASELINES)}, got {name!r}")
    return BASELINES[name].load()
