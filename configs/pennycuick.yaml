# Supplement Table 2, left half: the ESC dataset compared with Pennycuick (1982), J_edot only.
# Every axis is min, max, step, with n = 1 + (max - min)/step values (the paper's definition).
# The table's "phi_0" (deg) bounds are the initial heading psi0_deg; phi_deg is the fixed roll
# angle; z_0 is in m (the table says m/s). Upwind initial headings only (45..135 deg).
name: pennycuick
species: [WAN_a, BBA, GHA]
objectives: [edot]
axes:
  VW_ref_mps: {min: 2, max: 16, step: 2}
  z0_m: {min: 0.5, max: 8, step: 0.5}
  V0_mps: {min: 12, max: 20, step: 2}
  phi_deg: {min: -45, max: 45, step: 11.25}
  psi0_deg: {min: 45, max: 135, step: 22.5}
  CL0: {min: 0.5, max: 1.0, step: 0.25}
fixed:                  # any other ClimbConfig setting; unset ones keep their defaults
  z_ref_m: 31.5
  h0_m: 1.0e-3
  gamma0_deg: 0.0       # level flight: the paper lists no initial flight path angle (docs/paper-reading.md)
  dt_s: 0.005           # chosen by the step study (docs/dataset.md, "Integration step")
selection:
  complete_only: true   # only climbs ending at the top of the climb (climb_end):
                        # "(iv) For each complete trajectory, select one random instant"
  n_max_below: 3.0      # load factor below 3 over the whole climb
  VW_ref_below_mps: null
  sample_filter: airspeed_floor
  airspeed_floor_mps: {WAN_a: 8.98, BBA: 6.48, GHA: 6.54}   # Pennycuick (1982) Fig. 15
samples:
  resamples: 10         # ten uniform draws of one instant per kept climb
  seed: 0
  every_steps: 2        # candidate instants: every 2nd step (10 ms) and the last
  order: draw_then_filter   # one instant among all candidates, kept if it passes the
                            # filter (the paper's order); or filter_then_draw
chunk_size: 4000
paper:                  # the totals the supplement states, printed beside the grid's
  combinations: 103680
  simulations: 311040
