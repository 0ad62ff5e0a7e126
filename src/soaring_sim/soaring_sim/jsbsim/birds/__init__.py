"""The paper's birds as six-degree-of-freedom JSBSim gliders: a spec per species (spec.py),
one template (template.py), files written on demand (files.py), tuned inner loops
(tuning.py)."""
