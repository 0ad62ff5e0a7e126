"""The reproduction report: every claim of the paper, its evidence and a computed verdict."""
