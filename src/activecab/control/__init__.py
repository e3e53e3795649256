"""The cascade's controllers (thesis chapters 4-5): the force loop lives in
:mod:`activecab.control.force`."""
