"""Stable-Baselines3 agents for the riser tasks: configs, residual RL, env factories, evaluation.

The names below are imported on first use (PEP 562), so that importing a submodule such as
``agents.cli.train`` does not import SB3 and torch: an entry point can then say which extra is
missing (:mod:`riser_gym.extras`) instead of failing inside this package's import.
"""

from __future__ import annotations

import importlib

#: Each public name and the submodule that defines it.
_EXPORTS = {
    "ALGORITHMS": "agents.config",
    "RunConfig": "agents.run",
    "POLICY_NAMES": "agents.factory",
    "load_policy": "agents.factory",
    "make_model": "agents.factory",
    "make_vec_env": "agents.factory",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'agents' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
