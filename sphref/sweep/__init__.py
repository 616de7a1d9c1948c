"""``sphref sweep`` and ``sphref chart``: many scene runs on an executor, and their charts.

- :mod:`~sphref.sweep.cases` — a sweep's parts and cases, one case's run and
  its measured row, which finished runs are trusted;
- :mod:`~sphref.sweep.measures` — each scene's error measures of a finished run;
- :mod:`~sphref.sweep.plans` — the built-in sweeps (``work-precision``, ``stability``);
- :mod:`~sphref.sweep.definition` — a sweep from a built-in name or a TOML
  file, checked with one-line errors naming the key;
- :mod:`~sphref.sweep.engine` — the cases on a :class:`concurrent.futures.Executor`
  (in-process, a process pool, or a Dask cluster), ``DIR/results.csv``,
  resume, progress with an ETA;
- :mod:`~sphref.sweep.charts` — work-precision charts and stability maps;
- :mod:`~sphref.sweep.cli` — the two commands.

Layering: all but :mod:`~sphref.sweep.cli` are one layer, after the scenes
and before the study (whose work-precision and stability cells run the same
cases and draw the same charts); the commands are entry points, and this
package imports none of its modules on import. See docs/sweeps.md.
"""
