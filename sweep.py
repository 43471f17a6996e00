"""Run a sweep file on Ray: a grid of train.py + evaluate.py trials, or a Ray Tune search.

A shim for a checkout: the program is :mod:`agents.cli.sweep` (installed as ``riser-sweep``);
``python sweep.py --help`` prints its usage."""

from agents.cli.sweep import main

if __name__ == "__main__":
    main()
