"""The integrated simulation: time integration of the plant and the closed loop, sensors,
results (thesis chapters 3-6)."""
