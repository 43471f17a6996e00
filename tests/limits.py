"""Limits the tests share.

:data:`HANG_GUARD_S` bounds a subprocess only so that a hung one cannot stall the suite forever: it
is far above what any of them needs on a loaded 2-core machine (the slowest, an rl-zoo3 training
run, takes about two minutes alone), so a busy machine never fails a correct test. Progress is
checked by what the process writes (checkpoints, return codes), never by elapsed time.
"""

HANG_GUARD_S = 3600.0
