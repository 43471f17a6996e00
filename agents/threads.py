"""One thread for numba, torch and numpy's BLAS: how training runs, and how episodes are scored.

The agents' networks are small (two hidden layers of 64, batches of 256): an intra-op thread
pool costs more in fork and join than it gains, and on a shared machine every barrier waits for
a thread that another process has descheduled (``benchmarks/training.py --baseline`` measures
both). The simulator then steps its batch with the serial kernel (cached on disk; the parallel
one is compiled on first use in every process). Numpy's BLAS (a model-based law's Kalman filter:
small matrix products every period) spins its pool after each call and starves the env's step on
a machine of few cores (``benchmarks/controllers.py``, ``benchmarks/evaluation.py``). The
arithmetic, and so every number, is the same as with the libraries' own thread pools.

Numba's OpenMP threading layer shares the OpenMP runtime with torch and sets torch's thread
count back to one per core when it starts, so numba is started (and held to one thread) before
torch is set. Torch's setting is the process's, numba's the calling thread's.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator

__all__ = ["single_threaded", "single_threaded_learner"]


def _hold(numba_threads: int, torch_threads: int | None) -> None:
    """Set numba's threads (first: starting its threading layer resets torch's) and torch's
    (where ``torch_threads`` is not None)."""
    import numba

    numba.set_num_threads(numba_threads)
    if torch_threads is not None:
        import torch

        torch.set_num_threads(torch_threads)


def _load_blas() -> None:
    """Load scipy's BLAS before a limit is set: threadpoolctl limits the libraries loaded at the
    time, and numba's compiled code calls scipy's BLAS (``scipy.linalg.cython_blas``), which it
    loads on its first compilation, often inside the block, where the pool would keep its size."""
    import scipy.linalg  # noqa: F401


def single_threaded_learner() -> None:
    """Numba, torch and numpy's BLAS on one thread from now on (the process's training setting;
    it stays after training)."""
    from threadpoolctl import threadpool_limits

    _hold(1, 1)
    _load_blas()
    threadpool_limits(limits=1, user_api="blas")


@contextlib.contextmanager
def single_threaded() -> Iterator[None]:
    """Numba, torch (where the process has imported it: else its pool is never used) and
    numpy's BLAS on one thread inside the block, restored on exit (episode scoring,
    :func:`agents.evaluation.run_episodes`)."""
    import numba
    from threadpoolctl import threadpool_limits

    numba_threads = numba.get_num_threads()  # starts numba's threading layer before torch is read
    torch = sys.modules.get("torch")
    torch_threads = torch.get_num_threads() if torch is not None else None
    _hold(1, None if torch is None else 1)
    _load_blas()
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
    finally:
        _hold(numba_threads, torch_threads)
