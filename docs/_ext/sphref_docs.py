"""The documentation site's own Sphinx extension (``docs/conf.py`` loads it).

It does four small things, each so that the Markdown pages stay as they read
on GitHub and still build with every warning an error:

- :func:`read_notebook` reads a jupytext percent notebook for MyST-NB and
  gives it the Python kernel and language (the files carry none), so the
  code cells are highlighted and executed as Python.
- :func:`add_notebook_toctree` appends the notebooks' hidden toctree, in
  ``notebooks/render.py``'s ``ORDER``, to ``docs/notebooks.md`` when Sphinx
  reads it: a notebook added to ``ORDER`` appears on the site with no other
  edit, and the page itself has no toctree to show on GitHub.
- :func:`rewrite_source` makes two GitHub conventions resolve in Sphinx:

  * a raw HTML anchor ``<a id="NAME"></a>`` on a line of its own (as
    ``docs/investigations.md`` puts before its headings) becomes the MyST
    target ``(NAME)=``, so ``investigations.md#NAME`` links resolve;
  * a relative link to a repository file that is not a page of the site:
    a module of ``sphref`` or ``analytic`` (``../sphref/kernel.py``) becomes
    a reference to that module on the API pages; any other such file with a
    page suffix (``../benchmarks/ORACLE_RESULTS.md``) a download link
    (MyST's ``path:``), as MyST makes one by itself for other existing files.

  A link whose target does not exist is left alone, so Sphinx still warns
  about it (and the build fails).
- :func:`setup` adds the docstrings' "eq." and "Fig." to the abbreviations
  at which ``autosummary`` does not end a module's one-line summary
  ("continuity (the paper's eq. 5), ..." is not cut after "eq.").
- :func:`copy_mathjax` installs MathJax 2 into ``_static/mathjax`` with
  ``notebooks/render.py``'s :func:`install_mathjax` (the copy and its font
  configuration the rendered notebooks use), which ``mathjax_path`` points
  at: the pages load nothing from the network.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]

#: ``<a id="NAME"></a>`` alone on a line
_HTML_ANCHOR = re.compile(r'^<a id="([A-Za-z0-9_-]+)"></a>[ \t]*$', re.MULTILINE)
#: a Markdown link with a relative target: text, path, optional #anchor
_RELATIVE_LINK = re.compile(r"\[([^\]\n]+)\]\(((?:\.\./|\./)?[^()\s:#]+)(#[^()\s]*)?\)")


def read_notebook(text: str) -> Any:
    """A jupytext percent notebook, with the Python 3 kernel and language."""
    import jupytext
    from render import NOTEBOOK_KERNEL

    notebook = jupytext.reads(text, fmt="py:percent")
    notebook.metadata["kernelspec"] = dict(NOTEBOOK_KERNEL)
    notebook.metadata["language_info"] = {"name": "python", "pygments_lexer": "ipython3"}
    return notebook


def notebook_toctree(names: list[str] | tuple[str, ...]) -> str:
    """The hidden toctree of the notebooks ``names``, as seen from ``docs/``."""
    entries = "\n".join(f"../notebooks/{name}" for name in names)
    return f"\n\n```{{toctree}}\n:hidden:\n:maxdepth: 1\n\n{entries}\n```\n"


def add_notebook_toctree(app: Any, docname: str, source: list[str]) -> None:
    if docname == "docs/notebooks":
        from render import ORDER  # notebooks/render.py (conf.py puts notebooks/ on sys.path)

        source[0] += notebook_toctree(ORDER)


def _module_of(path: Path) -> str | None:
    """``sphref.kernel`` for ``ROOT/sphref/kernel.py``; ``None`` outside the two packages."""
    try:
        relative = path.relative_to(ROOT)
    except ValueError:
        return None
    if relative.suffix != ".py" or relative.parts[0] not in ("sphref", "analytic"):
        return None
    parts = list(relative.with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def rewrite_links(text: str, source_file: Path, *, is_page: Any, page_suffixes: tuple[str, ...]) -> str:
    """``text`` with its raw anchors and its links to non-page repository files
    rewritten (see the module docstring). ``is_page(path)``: whether the
    existing file ``path`` is a page of the site."""
    text = _HTML_ANCHOR.sub(r"(\1)=", text)

    def link(match: re.Match[str]) -> str:
        label, target, anchor = match.group(1), match.group(2), match.group(3) or ""
        path = (source_file.parent / target).resolve()
        if not path.is_file() or is_page(path):
            return match.group(0)
        module = _module_of(path)
        if module is not None:
            return f"{{py:mod}}`{label.replace('`', '')} <{module}>`"
        if path.suffix in page_suffixes:
            return f"[{label}](path:{target}{anchor})"
        return match.group(0)

    return _RELATIVE_LINK.sub(link, text)


def rewrite_source(app: Any, docname: str, source: list[str]) -> None:
    source_file = Path(app.env.doc2path(docname))
    if source_file.suffix != ".md":
        return
    found = app.env.found_docs

    def is_page(path: Path) -> bool:
        try:
            relative = path.relative_to(Path(app.srcdir).resolve())
        except ValueError:
            return False
        return relative.with_suffix("").as_posix() in found

    source[0] = rewrite_links(
        source[0], source_file, is_page=is_page, page_suffixes=tuple(app.config.source_suffix)
    )


def copy_mathjax(app: Any, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    from render import install_mathjax

    install_mathjax(Path(app.outdir) / "_static" / "mathjax")


#: abbreviations of the docstrings that end no sentence
ABBREVIATIONS = tuple(f"{before}{word}." for before in " (" for word in ("eq", "eqs", "Fig", "Figs"))


def setup(app: Any) -> dict[str, Any]:
    from sphinx.ext import autosummary

    # a module constant of autosummary, read when a summary is cut (not a configuration value)
    known = getattr(autosummary, "WELL_KNOWN_ABBREVIATIONS", None)
    if isinstance(known, tuple):
        autosummary.WELL_KNOWN_ABBREVIATIONS = known + tuple(a for a in ABBREVIATIONS if a not in known)
    app.connect("source-read", rewrite_source)
    app.connect("source-read", add_notebook_toctree)
    app.connect("build-finished", copy_mathjax)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
