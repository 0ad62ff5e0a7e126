"""What every node of the graph shares: the message contract, simulation time, ROS parameter
handling and a low-latency spin loop. Nothing of the physics lives here."""
