"""The scripts of results/studies/suite_diagnostics.md."""
