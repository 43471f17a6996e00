"""Shared test set-up. The tests are grouped by area: ``envs/`` (simulator, envs, other
libraries' clients), ``baselines/`` (the controllers, LQG), ``agents/`` (training, faults and
resume, sweeps, reporting), ``project/`` (docs, install, committed results). Nothing is marked
slow: the whole suite is the README's test command (about 9 minutes on 2 quiet cores;
pytest prints the ten slowest tests). The ``cross_backend`` marker selects the tests that compare
two floating-point programs (tolerances from tests/limits.py); tests/envs/test_cross_backend.py
reruns them on the plain x86-64 CPU paths, about a minute more."""

from __future__ import annotations


def pytest_report_header(config) -> list[str]:
    """The versions a failure report needs."""
    import gymnasium
    import numba
    import numpy

    return [
        f"numpy {numpy.__version__}, numba {numba.__version__}, gymnasium {gymnasium.__version__}",
        _cpu_paths(),
    ]


def _cpu_paths() -> str:
    """The CPU paths each library's floating-point programs take (the cross-backend tolerances
    are measured on two: tests/limits.py)."""
    import importlib.util

    import numba
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    simd = [name for name in __cpu_dispatch__ if __cpu_features__.get(name)]
    torch = "no torch"
    if importlib.util.find_spec("torch") is not None:
        import torch as torch_module

        torch = f"torch {torch_module.backends.cpu.get_cpu_capability()} kernels"
    numba_cpu = numba.config.CPU_NAME or "the host CPU"
    return f"numba for {numba_cpu}, {torch}, numpy SIMD {' '.join(simd) if simd else 'off'}"
