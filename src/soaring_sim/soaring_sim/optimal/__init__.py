"""Open optimal-control baseline: direct collocation with CasADi and IPOPT.

``collocation`` is a generic Hermite-Simpson transcription of a one-phase problem;
``climb_ocp`` poses the windward climb on the simulator's own model (``soaring_sim.core.model``);
``zhao_benchmark`` is the published minimum-wind-gradient loop (Zhao 2004, Darby et al.
2011) that checks the machinery; ``readings`` names the ways to pose the Fig. 2g problem
(t_f bound, guess, C_L box), ``fig2g`` and ``fig2g_plot`` make the paper's Fig. 2g study,
``fig2g_verdict`` holds it to the caption's four statements, and ``command`` is ``fig2g``.
"""
