"""The reference controllers, all speaking SB3's ``predict`` protocol (``from_env(env)`` builds
one for a registered task, single or batched):

- :class:`AdaptiveRobustController` (``adaptive``): the paper's adaptive robust boundary law
  (tanh + projection), the benchmark's reference; :class:`SgnAdaptiveController` (``sgn``),
  the sgn law it is compared with.
- :class:`PDController` (``pd``, tuned per task), :class:`ZeroController` (``zero``),
  :class:`AdaptivePDController` (``adaptive_pd``).
- :class:`LQGController` (``lqg``): Kalman filter + LQR on the env's exact cost.
- :class:`AdaptiveKFController`, :class:`SgnKFController`, :class:`PDKFController`
  (``adaptive_kf``, ``sgn_kf``, ``pd_kf``): the laws above on the filter's estimated rates.

The names, classes and table labels are one table, :data:`baselines.registry.BASELINES`
(``BASELINE_NAMES`` its names in table order, ``REFERENCE`` the adaptive law's name).

Imported lazily: ``import baselines`` costs nothing until a controller is asked for.
"""

from __future__ import annotations

import importlib

_WHERE = {
    "BASELINES": "baselines.registry",
    "BASELINE_NAMES": "baselines.registry",
    "REFERENCE": "baselines.registry",
    "AdaptiveGains": "baselines.adaptive",
    "AdaptiveRobustController": "baselines.adaptive",
    "SgnAdaptiveController": "baselines.adaptive",
    "AdaptivePDController": "baselines.adaptive_pd",
    "BoundaryPolicy": "baselines.base",
    "PDController": "baselines.classical",
    "ZeroController": "baselines.classical",
    "AdaptiveKFController": "baselines.estimated_rates",
    "PDKFController": "baselines.estimated_rates",
    "SgnKFController": "baselines.estimated_rates",
    "LQGController": "baselines.lqg",
    "LQGDesign": "baselines.lqg",
    "lq_optimal_cost": "baselines.lqg",
    "run_closed_loop": "baselines.rollout",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'baselines' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
