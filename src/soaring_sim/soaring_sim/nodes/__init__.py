"""The ROS nodes of this package: the vehicle (dynamics node, with its lockstep and real-time
drivers), the recorder that writes every run to a bag, and the vehicle's message templates."""
