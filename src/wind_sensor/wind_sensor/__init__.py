"""Measurement models of the ESC objective (J_edot, J_Wdot) and their ROS 2 node."""
