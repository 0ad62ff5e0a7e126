"""The paper's studies, each a study, a plot and a command: Fig. 2 (fig2), the ESC tuning
behind it (calibration) and the sensor-fault study (robustness)."""
