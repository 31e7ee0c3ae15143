"""Offline tuning: the improved PSO, the curve objective and its executors."""
