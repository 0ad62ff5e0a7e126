"""The least wind that sustains dynamic soaring (``soaring least_wind``): per species and
controller, the lowest VW_ref at which a flight of cycles holds its horizon and loses no energy
over its last ten cycles, beside the periodic optimal cycle of least wind."""
