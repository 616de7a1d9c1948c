"""Build the documentation site: the pages, the executed teaching notebooks and the API reference.

    pip install -e '.[docs]'
    python docs/build.py                  # writes build/docs/; open build/docs/index.html

This is one ``sphinx-build`` (configuration: ``docs/conf.py``)::

    sphinx-build -W --keep-going -E -a -c docs -b html . build/docs

from the repository root, whatever the current directory:

- ``-W --keep-going``: every warning is an error, and all of them are listed
  before the build fails. Sphinx warns on a MyST link whose target does not
  exist (a page, a heading anchor, a file), on an ``automodule`` that does not
  import, on malformed reStructuredText in a docstring, on a notebook cell
  that raises, and on a page that no toctree reaches.
- ``-E -a``: a fresh environment and every page written, so the notebooks are
  executed again and a build never shows the outputs of older code.

``--no-execute`` adds ``-D nb_execution_mode=off``: the notebooks are rendered
without outputs, in well under a minute instead of minutes (what
``tests/test_docs_site.py`` builds). ``--out DIR`` writes elsewhere. Any
further arguments go to ``sphinx-build`` unchanged.

The site needs no network, to build or to read: MathJax is a local copy
(``docs/conf.py``). Measured build times are in ``benchmarks/SUITE_RESULTS.md``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def sphinx_arguments(out: Path, *, execute: bool = True, extra: Sequence[str] = ()) -> list[str]:
    """The ``sphinx-build`` arguments of the site written to ``out``."""
    arguments = ["-W", "--keep-going", "-E", "-a", "-c", str(ROOT / "docs"), "-b", "html"]
    if not execute:
        arguments += ["-D", "nb_execution_mode=off"]
    return [*arguments, *extra, str(ROOT), str(out)]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "build" / "docs", help="default: build/docs")
    parser.add_argument(
        "--no-execute", action="store_true", help="render the notebooks without running them (fast)"
    )
    args, extra = parser.parse_known_args(argv)
    try:
        from sphinx.cmd.build import build_main
    except ImportError:
        print("docs/build.py needs the docs extra: pip install -e '.[docs]'", file=sys.stderr)
        return 2
    status = build_main(sphinx_arguments(args.out, execute=not args.no_execute, extra=extra))
    if status == 0:
        print(f"site written: {args.out / 'index.html'}")
    return status


if __name__ == "__main__":
    sys.exit(main())
