"""Shared test set-up. The tests are grouped by area: ``envs/`` (simulator, envs, other
libraries' clients), ``baselines/`` (the controllers, LQG), ``agents/`` (training, faults and
resume, sweeps, reporting), ``project/`` (docs, install, committed results). Nothing is marked
slow: the whole suite is the README's test command (about 9 minutes on 2 quiet cores;
pytest prints the ten slowest tests)."""

from __future__ import annotations


def pytest_report_header(config) -> list[str]:
    """The versions a failure report needs."""
    import gymnasium
    import numba
    import numpy

    return [f"numpy {numpy.__version__}, numba {numba.__version__}, gymnasium {gymnasium.__version__}"]
