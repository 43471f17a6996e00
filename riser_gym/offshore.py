"""The composite ``offshore`` family of the suite's version 2 (issue 34): every scenario at once.

A riser in service has vortex-induced vibration, heave-driven tension, slow thrusters and faulty
sensors together; composing them is where a hand design gets hard (each scenario-aware design of
:mod:`baselines.aware` is a separate augmentation) and where learning is claimed to help. Each
level of :data:`LEVELS_V2` is the union of the four scenarios' version-2 settings at the same
level and split (less VIV's cost on the vibration about the mean shape, :data:`NOT_COMPOSED`):
the wake oscillators and their current locking the riser's second mode (:mod:`riser_gym.wake`),
the heave's swell in the vessel-swing mode's Mathieu tongue (:mod:`riser_gym.heave`), the
actuator's saturation, rate limit, lag and delay (:mod:`riser_gym.envs.actuator`) and the
sensors' dropouts, bias drift and outliers (:mod:`riser_gym.envs.sensor_faults`). The four set
disjoint :class:`~riser_gym.envs.task.TaskConfig` fields, so the union is well defined (checked at
import). The transfer splits are the components': the test split has each scenario's held-out
conditions.
"""

from __future__ import annotations

from types import MappingProxyType

from riser_gym import heave, wake
from riser_gym.envs import actuator, sensor_faults

__all__ = ["COMPONENTS", "LEVELS_V2", "NOT_COMPOSED"]

#: The scenarios composed, with the module whose ``LEVELS_V2`` each is read from.
COMPONENTS = MappingProxyType({"viv": wake, "heave": heave, "actuator": actuator, "sensor_faults": sensor_faults})


#: The settings of the components that are not composed: VIV v2's cost on the vibration about the
#: mean shape. The offshore task charges the displacement from rest, as every other task: the
#: composite's objective is station keeping (the vessel's offset, which the heave's swing mode and
#: the slow thrusters drive) as well as the riser's vibration, and the vibration cost, which does
#: not charge a rigid rotation about the seabed pin, would leave the vessel free to drift (zero
#: control drifts tens of metres on the random task). In the v2 VIV currents (about 1 m/s) the mean
#: drag's static bow is about 0.1 m, well below the locked mode's vibration, so it is not the score.
NOT_COMPOSED = ("displacement_reference",)


def _compose(level: str, split: str) -> dict:
    out: dict = {}
    for name, module in COMPONENTS.items():
        settings = {k: v for k, v in module.LEVELS_V2[level][split].items() if k not in NOT_COMPOSED}
        shared = set(out) & set(settings)
        if shared:
            raise ValueError(f"offshore: scenario {name!r} sets {sorted(shared)}, already set by another")
        out.update(settings)
    return out


LEVELS_V2 = {
    level: {split: _compose(level, split) for split in ("train", "test")} for level in ("easy", "medium", "hard")
}
