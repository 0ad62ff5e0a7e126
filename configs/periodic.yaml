# Closed loops (the paper's Fig. 1 "periodic" shape) that hold at VW_ref 17 m/s: the guidance's
# defaults were chosen for the travelling shape and strike the sea in their first loop.
# Found by a cross-entropy search of the guidance's settings (2026-12-22, WAN, constant C_L,
# 300 s from three starts); docs/cycles.md. Use: soaring soar --params-file configs/periodic.yaml
shape: periodic
VW_ref_mps: 17.0
CL0: 1.5
pullup_heading_deg: 33.2
pullup_bank_deg: 44.8
lower_turn_height_m: 1.2
level_height_m: 2.51
top_height_m: 7.94
top_bank_deg: 57.4
gamma_gain_per_s: 2.29
skim_time_s: 1.16
roll_gain_per_s: 9.67
pullout_lead_s: 1.26
pullout_arc_share: 1.15
