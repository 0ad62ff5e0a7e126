"""Field data as biologists hold them: Movebank GPS tracks with an environmental wind
annotation, read into the samples of the Fig. 3 / Table 3 comparison by Richardson et al.'s
(2018) definitions (``read_movebank``; columns, tracks, steps and settings in their modules)."""

from .reading import MovebankField, read_movebank
from .settings import SETTINGS, MovebankSettings

__all__ = ['SETTINGS', 'MovebankField', 'MovebankSettings', 'read_movebank']
