"""Controllers of the cascade (thesis chapters 4-5): allocation (4.1), discrete filters and
PID (backward Euler, 4.2.2), the outer loops for roll, pitch and heave (4.2-4.3) and their
design on python-control, and the IMC force loop (5.6) in :mod:`activecab.control.force`."""
