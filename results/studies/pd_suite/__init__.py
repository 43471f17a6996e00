"""The scripts of results/studies/pd_suite.md."""
