"""Parameter sweeps and Monte-Carlo runs of scenarios, on local processes or a Dask cluster.

A sweep is the product of grids over scenario fields (:mod:`~vs_drake.sweeps.grid`),
each point run once per seed (:mod:`~vs_drake.sweeps.plan`). A run is a pure function
of its scenario (:mod:`~vs_drake.sweeps.run_point`), executed by a pool of local
processes (:mod:`~vs_drake.sweeps.local_pool`) or a Dask cluster
(:mod:`~vs_drake.sweeps.dask_cluster`), its row appended to a CSV that a rerun resumes
(:mod:`~vs_drake.sweeps.results_file`). :mod:`~vs_drake.sweeps.heat_map` turns the
rows into a map over two fields. ``vs-drake sweep`` and ``vs-drake plot-sweep`` are the
command-line faces.
"""
