"""The exported cases, built once and kept (docs/oracle.md#the-case-cache).

``sphref oracle check`` without ``--cases`` used to build every case and
its reference answers in memory on each run (15 to 25 s, most of it the
10^5-particle cases). Now it exports them once into a cache directory and
reads the files afterwards, each file's SHA-256 checked against the
manifest as for any export.

The directory is ``<root>/v<case-set version>-<key>``, where ``root`` is
``$SPHREF_ORACLE_CACHE``, else ``$XDG_CACHE_HOME/sphref/oracle``, else
``~/.cache/sphref/oracle``, and ``key`` starts the SHA-256 of the case-set
version, the sphref, NumPy and SciPy versions and the source of every
module of the ``sphref`` package: any change to the code that computes the
cases or their answers (an edited formula, a new NumPy) builds a new
directory instead of reusing stale answers. The export is written into a
temporary directory beside it and renamed into place, so two checks
started together never see half a cache. Cost: reading ~1 MB of source to
hash it; the first run pays one export.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import scipy

from .. import __version__
from .cases import CASE_SET_VERSION
from .export import MANIFEST, export

#: suffix of a cache without the ~10^5-particle cases (tests)
_SMALL = "-small"


def default_root() -> Path:
    """The cache root (see the module docstring)."""
    if os.environ.get("SPHREF_ORACLE_CACHE"):
        return Path(os.environ["SPHREF_ORACLE_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "sphref" / "oracle"


def key() -> str:
    """What the cached answers depend on, hashed (16 hex digits)."""
    digest = hashlib.sha256()
    for part in (str(CASE_SET_VERSION), __version__, np.__version__, scipy.__version__):
        digest.update(part.encode() + b"\0")
    package = Path(__file__).resolve().parent.parent
    for source in sorted(package.rglob("*.py")):
        digest.update(str(source.relative_to(package)).encode() + b"\0")
        digest.update(source.read_bytes())
    return digest.hexdigest()[:16]


def cached_export(root: Path | None = None, *, include_large: bool = True) -> Path:
    """The directory of an export of the current cases under ``root``
    (:func:`default_root`), written first if it is not there yet.

    ``OSError`` when ``root`` cannot be created or written.
    """
    root = default_root() if root is None else root
    suffix = "" if include_large else _SMALL
    directory = root / f"v{CASE_SET_VERSION}-{key()}{suffix}"
    if (directory / MANIFEST).is_file():
        return directory
    root.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".building-", dir=root))
    try:
        export(staging, include_large=include_large)
        try:
            staging.rename(directory)
        except OSError:
            if not (directory / MANIFEST).is_file():  # not another check's finished export
                raise
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
    return directory


def verified(directory: Path) -> Path:
    """A cache directory of :func:`cached_export` after checking every file
    against its SHA-256; a damaged one is removed and built again, once."""
    from .check import load_cases

    try:
        for _ in load_cases(directory):
            pass
        return directory
    except ValueError:
        shutil.rmtree(directory, ignore_errors=True)
    rebuilt = cached_export(directory.parent, include_large=not directory.name.endswith(_SMALL))
    for _ in load_cases(rebuilt):
        pass
    return rebuilt
