"""The integrated simulation: kernel, cascade wiring, sensors, results."""
