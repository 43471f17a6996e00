"""The scripts of results/studies/lqg_ceiling.md."""
