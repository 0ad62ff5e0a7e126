"""Extremum-seeking control of the lift coefficient: the law, and its ROS 2 node."""
