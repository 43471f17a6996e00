"""The task suite: scenarios that break the nominal linear model, each at three levels and two splits.

Each scenario is a physical model documented in ``docs/scenarios/<scenario>.md`` and owned by
one module, whose ``LEVELS`` table gives, per level, the :class:`~riser_gym.envs.task.TaskConfig`
keyword arguments of the training split and of a disjoint test split:

* ``viv``: vortex-induced vibration from a wake oscillator per node (:mod:`riser_gym.wake`);
* ``actuator``: thrust saturation, rate limit, thruster lag and transport delay
  (:mod:`riser_gym.envs.actuator`);
* ``sensor_faults``: sensor dropout with a validity mask, bias drift and outliers
  (:mod:`riser_gym.envs.sensor_faults`);
* ``heave``: vessel heave from a wave spectrum varying the top tension, with tensioner
  end-stops (:mod:`riser_gym.heave`).

Every suite task is the random task (:data:`riser_gym.registration.ENV_IDS`
``RiserVessel3DRandom-v1``: randomised plant, sensor noise) plus its scenario's model. It is
registered as ``Riser<Scenario><Level>-v<version>`` with the kwargs ``scenario`` and ``level``
(and ``suite_version`` for version 2); the split is the kwarg ``split`` (``"train"``, the
default, or ``"test"``): ``gym.make("RiserVIVHard-v1", split="test")``. Train on the training
split; report the test split.

Two versions of the suite are registered side by side (:data:`VERSIONS`):

* **v1** (``Riser<Scenario><Level>-v1``, each module's ``LEVELS``): the suite the committed
  results were recorded on, kept unchanged so that they stay reproducible;
* **v2** (``Riser<Scenario><Level>-v2``, each module's ``LEVELS_V2``, issue 34): scenarios whose
  mechanism drives the cost. VIV is scored on the vibration about the mean shape
  (``displacement_reference="mean_shape"``, :class:`riser_gym.envs.task.TaskConfig`) in currents
  that lock the riser's second mode, the one with the largest top participation; heave sits in
  the first Mathieu tongue of the vessel-swing mode with a tensioner stiff enough to make the
  uncontrolled riser parametrically unstable; and the composite ``offshore`` family
  (:mod:`riser_gym.offshore`) has all four mechanisms at once.
"""

from __future__ import annotations

import importlib
from types import MappingProxyType

__all__ = [
    "LEVELS",
    "SCENARIOS",
    "SCENARIOS_V2",
    "SPLITS",
    "VERSIONS",
    "earlier_twin",
    "scenario_kwargs",
    "suite",
    "suite_id",
]

#: Scenario name -> (the module whose ``LEVELS`` defines it, the name in ids and tables).
SCENARIOS = MappingProxyType(
    {
        "viv": ("riser_gym.wake", "VIV"),
        "actuator": ("riser_gym.envs.actuator", "Actuator"),
        "sensor_faults": ("riser_gym.envs.sensor_faults", "SensorFaults"),
        "heave": ("riser_gym.heave", "Heave"),
    }
)
#: Version 2's scenarios (issue 34): version 1's, each with its own ``LEVELS_V2``, and the
#: composite ``offshore`` family of all four at once.
SCENARIOS_V2 = MappingProxyType({**SCENARIOS, "offshore": ("riser_gym.offshore", "Offshore")})
LEVELS = ("easy", "medium", "hard")
SPLITS = ("train", "test")
#: The suite's versions: 1, the committed results' suite; 2, the mechanism-driven suite.
VERSIONS = (1, 2)
_TABLES = {1: (SCENARIOS, "LEVELS"), 2: (SCENARIOS_V2, "LEVELS_V2")}


def suite_id(scenario: str, level: str, version: int = 1) -> str:
    """The registered id of ``scenario`` at ``level`` in the suite's ``version``
    (``RiserVIVHard-v1``, ``RiserOffshoreHard-v2``)."""
    _check(scenario, level, "train", version)
    return f"Riser{_TABLES[version][0][scenario][1]}{level.capitalize()}-v{version}"


def suite(version: int = 1) -> dict[str, dict[str, str]]:
    """Every id of the suite's ``version`` as ``{scenario: {level: id}}``, in table order."""
    _check_version(version)
    scenarios = _TABLES[version][0]
    return {scenario: {level: suite_id(scenario, level, version) for level in LEVELS} for scenario in scenarios}


def _check_version(version) -> None:
    if isinstance(version, bool) or version not in VERSIONS:
        raise ValueError(f"suite_version must be one of {list(VERSIONS)}, got {version!r}")


def _check(scenario, level, split, version: int = 1) -> None:
    _check_version(version)
    known = _TABLES[version][0]
    if scenario not in known:
        raise ValueError(f"scenario must be one of {list(known)} in suite v{version}, got {scenario!r}")
    if level not in LEVELS:
        raise ValueError(f"level must be one of {list(LEVELS)}, got {level!r}")
    if split not in SPLITS:
        raise ValueError(f"split must be one of {list(SPLITS)}, got {split!r}")


def scenario_kwargs(scenario: str, level: str, split: str = "train", version: int = 1) -> dict:
    """The :class:`~riser_gym.envs.task.TaskConfig` kwargs the scenario sets at ``level`` on
    ``split`` in the suite's ``version`` (a fresh dict: JSON-safe names and numbers)."""
    _check(scenario, level, split, version)
    scenarios, attribute = _TABLES[version]
    table = getattr(importlib.import_module(scenarios[scenario][0]), attribute)
    return _copy(table[level][split])


def earlier_twin(scenario: str, level: str, version: int) -> str | None:
    """The id of the same task in an earlier version of the suite (every split's settings equal:
    the same episodes seed by seed, so its committed results are this task's), or ``None``."""
    _check(scenario, level, "train", version)
    for earlier in VERSIONS[: VERSIONS.index(version)]:
        if scenario in _TABLES[earlier][0] and all(
            scenario_kwargs(scenario, level, split, earlier) == scenario_kwargs(scenario, level, split, version)
            for split in SPLITS
        ):
            return suite_id(scenario, level, earlier)
    return None


def _copy(value):
    if isinstance(value, dict):
        return {key: _copy(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_copy(item) for item in value)
    return value
