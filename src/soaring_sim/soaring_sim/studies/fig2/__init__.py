"""Fig. 2: energy gained against roll angle, three species, both objectives."""
