"""Tools for any rosbag2 MCAP bag (the project's own and those of ``ros2 bag record``): info,
play, recover, and the bag-in-the-loop test of a controller. ``soaring bag`` is their command."""
