"""Presentation: plots and reports drawn from a run's result (uses everything below)."""
