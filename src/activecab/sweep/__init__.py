"""Design-space sweeps and controller tuning on Dask.

:mod:`~activecab.sweep.spec` reads the sweep file, :mod:`~activecab.sweep.run` runs its
points on a Dask cluster (append-only results, resumable), :mod:`~activecab.sweep.tune`
tunes the outer-loop design with Optuna trials on the same cluster and
:mod:`~activecab.sweep.report` draws the sweep's report.
"""
