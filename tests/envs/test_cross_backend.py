"""Every cross-backend test again on the plain x86-64 CPU paths, so that the README's test command
checks tests/limits.py's tolerances on two sets of floating-point programs, not only on the ones
this machine's CPU selects. The inner run is ``python -m pytest -m cross_backend`` with numba
compiled for a generic CPU (no AVX-512, no FMA), torch's non-vectorised kernels, numpy's SIMD
loops off and the BLAS and oneDNN kernels at SSE4 (benchmarks/cross_backend.py's
``baseline_cpu_environment``, the paths DRIFT was measured on besides the native ones). numba's
on-disk cache keys each build on the CPU name and features, so the generic build is cached beside
the native one, never mistaken for it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from benchmarks.cross_backend import baseline_cpu_environment
from tests.limits import HANG_GUARD_S

#: Set in the inner run: this test is not marked cross_backend, and skips itself there as well.
INNER_RUN = "RISER_GYM_CROSS_BACKEND_INNER"
ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.skipif(INNER_RUN in os.environ, reason="the inner run of this test: it does not recurse")
def test_the_cross_backend_tests_pass_on_the_baseline_cpu_paths():
    env = dict(os.environ, **baseline_cpu_environment(), **{INNER_RUN: "1"})
    command = [sys.executable, "-m", "pytest", "-m", "cross_backend", "-rs", "-p", "no:cacheprovider"]
    result = subprocess.run(command, env=env, cwd=ROOT, capture_output=True, text=True, timeout=HANG_GUARD_S)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output[-6000:]  # 5 if the marker selected nothing
    # the variables took: the inner run's header names the paths it ran (tests/conftest.py)
    assert "numba for generic, torch DEFAULT kernels, numpy SIMD off" in output, output[:2000]
    skips = [line for line in output.splitlines() if line.startswith("SKIPPED")]
    assert all("no CUDA device" in line for line in skips), skips  # only the GPU test, without a GPU
