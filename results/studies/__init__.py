"""The studies that found the benchmark's recipes and read its results: one page per study,
``results/studies/<name>.md``, its runs and scripts in ``results/studies/<name>/``. A script that
imports ``results`` runs from the repository root as ``python -m results.studies.<name>.<script>``;
none of them is part of the pipeline that rebuilds the tables (``results.reproduce``)."""
