"""The bird-in-the-loop graph: the launcher that starts and supervises the node processes,
its command (soaring_graph), CPU placement, and the figure of one climb."""
