"""activecab: design, simulate and size an active hydraulic cabin suspension for a
forestry forwarder, after the thesis "Design of an active suspension system for forwarder
cabin".

Packages follow the physics and the cascade: :mod:`activecab.params`,
:mod:`activecab.mechanics`, :mod:`activecab.hydraulics`, :mod:`activecab.control`,
:mod:`activecab.excitation`, :mod:`activecab.comfort`, :mod:`activecab.sizing`,
:mod:`activecab.simulation`, :mod:`activecab.report` and the command line
:mod:`activecab.cli`.
"""

__version__ = "0.1.0"
