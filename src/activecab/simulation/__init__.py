"""Time integration of the plant and the closed loop (thesis chapters 3-6)."""
