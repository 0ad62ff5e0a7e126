"""The physics and its settings, free of ROS: the point-mass model, the species, RK4, the climb
settings (ClimbConfig), one climb (climb.fly_climb) and many at once (batch), the quantities
derived from a state, a climb's summary, and the paper's readings (paper_reading)."""
