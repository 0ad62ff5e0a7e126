"""The ESC tuning and the Fig. 2 set-up: a staged batch search against the paper's ranges."""
