"""Offline analysis of the project's bags: run tables now, field-data comparisons to come."""
