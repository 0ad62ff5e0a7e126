"""Sensor faults (noise, bias, delay, dropout, quantisation) against the energy gained."""
