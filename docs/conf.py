"""Sphinx configuration of the documentation site (``python docs/build.py`` builds it).

The source directory is the repository root and this file's directory
``docs/`` the configuration directory (``sphinx-build -c docs . build/docs``);
only these sources are read (``include_patterns``):

- the pages ``docs/*.md`` (MyST Markdown), ``docs/index.md`` the root;
- the API reference ``docs/api/*.md``, whose ``automodule`` directives render
  the modules' docstrings (plain reStructuredText with Sphinx roles, no
  NumPy-style sections, so ``sphinx.ext.napoleon`` is not needed);
- the teaching notebooks ``notebooks/NAME.py`` (jupytext percent format) for
  each ``NAME`` of ``notebooks/render.py``'s ``ORDER``, read by MyST-NB and
  executed at build time (``nb_execution_mode``; the fast test turns it off).

With the repository root as the source directory, the relative links the
pages use on GitHub resolve unchanged: ``docs/notebooks.md`` links
``../notebooks/spin_down.py``, which is the source of that notebook's page.
The little that GitHub and Sphinx read differently is handled, openly, by the
local extension ``docs/_ext/sphref_docs.py`` (the notebooks' toctree, raw
HTML anchors, links to repository files that are not pages, the MathJax copy).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
sys.path[:0] = [str(ROOT), str(NOTEBOOKS), str(ROOT / "docs" / "_ext")]

from render import MATHJAX_QUERY, ORDER, kernel_environment  # noqa: E402  (notebooks/render.py)

import sphref  # noqa: E402

# -- the notebooks' kernel: ``teaching`` beside them, figures inline (as notebooks/render.py's execute)
os.environ.update(kernel_environment(os.environ))

project = "sphref"
author = "the sphref authors"
copyright = "the sphref authors, MIT licence"
release = version = getattr(sphref, "__version__", "0.1.0")

extensions = [
    "myst_nb",  # also sets up myst_parser for the .md pages
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "sphref_docs",  # docs/_ext/sphref_docs.py
]

root_doc = "docs/index"
include_patterns = ["docs/*.md", "docs/api/*.md", *(f"notebooks/{name}.py" for name in ORDER)]
exclude_patterns = ["build", ".venv*", "**/.ipynb_checkpoints"]

# -- MyST: GitHub-style heading anchors, so links like scenes.md#spin-down resolve
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath", "amsmath"]
# the notebooks write display math inside paragraphs (`text: $$ ... $$ more text`), as Jupyter allows
myst_dmath_double_inline = True
# the MathJax 2 below finds the \( \) that MyST writes; the MathJax 3/4 options MyST would set do not apply
myst_update_mathjax = False

# -- MyST-NB: the notebooks as jupytext percent files, executed in a temporary directory
nb_custom_formats = {".py": "sphref_docs.read_notebook"}
nb_execution_mode = "force"
nb_execution_in_temp = True
nb_execution_timeout = 600  # per cell (s), notebooks/render.py's CELL_TIMEOUT_S
nb_execution_raise_on_error = True

# -- autodoc
# each object once, on the page of the module that defines it: a package's or module's __all__ also
# lists names it re-exports (sphref.study.result re-exports sphref.report's blocks), so it is not followed
autodoc_default_options = {
    "members": True,
    "undoc-members": True,
    "show-inheritance": True,
    "ignore-module-all": True,
}
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autosummary_generate = False
# [source] links to the module that documents an object (following an object to its __module__ sends
# module constants such as floats to "builtins", a page viewcode lists but cannot write)
viewcode_follow_imported_members = False

# -- HTML
html_theme = "furo"
html_title = "sphref"
html_static_path: list[str] = []
html_extra_path = ["_extra"]
# MathJax 2, copied into _static/mathjax by sphref_docs.copy_mathjax (no network)
mathjax_path = f"mathjax/MathJax.js?{MATHJAX_QUERY}"  # as notebooks/render.py
