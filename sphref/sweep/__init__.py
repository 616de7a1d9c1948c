"""``sphref sweep`` and ``sphref chart``: many scene runs on an executor, and their charts.

- :mod:`~sphref.sweep.definition` — a sweep from a built-in name
  (``work-precision``, ``stability``; :mod:`sphref.study.sweep_plans`) or a
  TOML file, checked with one-line errors naming the key;
- :mod:`~sphref.sweep.engine` — the cases on a :class:`concurrent.futures.Executor`
  (in-process, a process pool, or a Dask cluster), ``DIR/results.csv``,
  resume, progress with an ETA;
- :mod:`~sphref.sweep.cli` — the two commands.

The cases themselves (what one run is, how it is measured, which finished
runs are trusted) are the study's: :mod:`sphref.study.sweep_cases`; the
charts are :mod:`sphref.study.charts`. See docs/sweeps.md.
"""
