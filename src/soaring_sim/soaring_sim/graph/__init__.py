"""The bird-in-the-loop graph: the launcher that starts and supervises the node processes,
its command (soaring demo), CPU placement, and the figure of one climb."""
