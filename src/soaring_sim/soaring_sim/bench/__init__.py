"""Benchmarks that print figures: the graph, real time, the sweeps and the optimal baseline."""
