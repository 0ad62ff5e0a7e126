# Supplement Table 2, right half: the ESC dataset compared with Richardson et al. (2018),
# WAN (b) with J_edot and J_Wdot. Every axis is min, max, step, n = 1 + (max - min)/step.
# The table's "phi_0" (deg) bounds are the initial heading psi0_deg (across-wind 0..45 and
# 135..180 besides upwind 45..135); phi_deg is the fixed roll angle; z_0 is in m.
name: richardson
species: [WAN_b]
objectives: [edot, wdot]
axes:
  VW_ref_mps: {min: 3, max: 17, step: 2}
  z0_m: {min: 0.5, max: 8, step: 0.5}
  V0_mps: {min: 12, max: 20, step: 2}
  phi_deg: {min: -45, max: 45, step: 11.25}
  psi0_deg: {min: 0, max: 180, step: 22.5}
  CL0: {min: 0.5, max: 1.0, step: 0.25}
fixed:
  z_ref_m: 10.0
  h0_m: 0.03
  gamma0_deg: 0.0       # level flight: the paper lists no initial flight path angle (docs/paper-reading.md)
  dt_s: 0.005           # chosen by the step study (docs/dataset.md, "Integration step")
selection:
  complete_only: true   # only climbs ending at the top of the climb (climb_end):
                        # "(iv) For each complete trajectory, select one random instant"
  n_max_below: 3.0      # load factor below 3 over the whole climb
  VW_ref_below_mps: 15.0
  sample_filter: upwind # instants with 0 < psi < 180 deg and dy/dt > 0
samples:
  resamples: 10
  seed: 0
  every_steps: 2
  order: draw_then_filter   # as the paper orders it; or filter_then_draw
chunk_size: 4000
paper:
  combinations: 186624
  simulations: 373248
