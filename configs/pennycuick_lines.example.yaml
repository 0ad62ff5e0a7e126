# The format of published regression lines for `soaring compare --style pennycuick --lines`
# (bio_compare/reference_lines.py): V_a = slope (V_g - V_a) + intercept, per species.
#
# THE NUMBERS BELOW ARE ILLUSTRATIVE, NOT A READING OF PENNYCUICK (1982), FIG. 11: the paper
# compares with lines it read from that figure but does not print them, and the figure is not
# in this repository. Replace each line with your own reading of the figure (and say so in
# `figure` and `source`); the command prints the paper's Table 4 errors beside yours.
- species: WAN               # wandering albatross (the paper's WAN (a))
  slope: -0.30               # of V_a on V_g - V_a, dimensionless
  intercept: 15.5            # m/s
  mean_V_a_mps: 15.5         # optional: the mean airspeed, for the mean-airspeed error
  figure: illustrative values, not read from Pennycuick (1982) Fig. 11
  source: the format's example
- species: BBA               # black-browed albatross
  slope: -0.25
  intercept: 13.0
  mean_V_a_mps: 13.0
  figure: illustrative values, not read from Pennycuick (1982) Fig. 11
  source: the format's example
- species: GHA               # grey-headed albatross
  slope: -0.25
  intercept: 13.5
  mean_V_a_mps: 13.5
  figure: illustrative values, not read from Pennycuick (1982) Fig. 11
  source: the format's example
