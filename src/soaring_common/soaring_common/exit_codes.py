"""The exit codes every command and node of the project uses (no ROS import, so the offline
analysis can use them on a machine without ROS wheels)."""

from __future__ import annotations

EXIT_OK = 0
EXIT_BAD_INPUT = 2
"""Exit code of a refusal: a bad option, parameter, setting or file (one line on stderr)."""
EXIT_RUN_FAILED = 3
"""A run that started and failed: a node died, a solve did not finish, a graph timed out."""
EXIT_PEER_LOST = 3
"""A node whose peer left the graph mid-run (a run failure)."""
EXIT_INTERRUPTED = 130
"""Ctrl-C or SIGTERM (128 + SIGINT, as a shell reports it)."""
EXIT_BROKEN_PIPE = 141
"""Standard output closed by its reader while the command wrote to it (``soaring bag info BAG |
head -1``): the command ends quietly with 128 + SIGPIPE, what a shell reports for ``yes | head
-1`` (soaring_common.cli.quiet_broken_pipe)."""
