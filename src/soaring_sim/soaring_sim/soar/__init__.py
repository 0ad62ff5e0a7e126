"""Dynamic soaring cycle after cycle (``soaring soar``): the flight's defaults, the controllers
one switch away, the roll schedule held fixed, the outputs of a flight and its figure."""
