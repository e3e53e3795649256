"""Ride comfort: ISO 2631-1 weightings and metrics, Directive 2002/44/EC exposure.

- :mod:`~activecab.comfort.iso2631`: the weightings Wk, Wd, We, Wc, Wf as second-order
  sections (analog and digital) and the metrics (r.m.s., running r.m.s., MTVV, crest
  factor, VDV, vibration total value).
- :mod:`~activecab.comfort.directive`: A(8), daily VDV, action and limit values, and the
  verdict as the directive gives it (:func:`~activecab.comfort.directive.assess`: both
  measures, the worse of the two, which applies).
- :mod:`~activecab.comfort.methods`: when ISO 2631-1 6.3 calls for the additional methods
  (crest factor, MTVV/a_w, VDV ratio).
- :mod:`~activecab.comfort.seat`: accelerations at the seat point from the upper frame's
  heave, roll and pitch.
- :mod:`~activecab.comfort.spectra`: PSDs, band r.m.s., one-third-octave bands,
  transmissibility.
- :func:`evaluate`: everything above for one run, as a :class:`ComfortResult`;
  :mod:`~activecab.comfort.report` turns it into table rows.
"""

from activecab.comfort.evaluate import SUMMARY_UNITS, ComfortResult, evaluate, evaluate_seat
from activecab.comfort.seat import SeatMotion, seat_motion, seat_point

__all__ = ["evaluate", "evaluate_seat", "ComfortResult", "SUMMARY_UNITS", "SeatMotion",
           "seat_motion", "seat_point"]
