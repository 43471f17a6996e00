"""The benchmark's results: the manifest of committed experiments (``experiments.yaml``), the
tables and figures generated from their held-out evaluations, and the commands that make them
(``python -m results.reproduce``). A package so that its scripts share the manifest's reader;
not installed with riser-gym."""
