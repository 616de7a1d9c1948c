"""The oracle kit: golden cases, their export, a tolerance model and a
checker, for authors of faster SPH codes (docs/oracle.md).

- :mod:`sphref.oracle.cases`: the cases (layouts, states, the cut margin);
- :mod:`sphref.oracle.reference`: their reference answers and tolerance scales;
- :mod:`sphref.oracle.tolerance`: the error measure and its bounds;
- :mod:`sphref.oracle.export`: ``sphref oracle export DIR``;
- :mod:`sphref.oracle.check`: ``sphref oracle check``;
- :mod:`sphref.oracle.compare`: one row, and what is wrong with a failing one;
- :mod:`sphref.oracle.worker`: a target run in its own process, with a time limit;
- :mod:`sphref.oracle.cache`: the cases exported once and kept;
- :mod:`sphref.oracle.targets`: the project's backends as check targets;
- :mod:`sphref.oracle.cli`: the command line.
"""
