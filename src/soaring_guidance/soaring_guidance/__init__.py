"""Dynamic-soaring guidance: the phases of a cycle turned into roll-rate commands."""
