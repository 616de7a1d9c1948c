"""``sphref oracle export DIR`` and ``sphref oracle check ...`` (docs/oracle.md).

Commands::

    sphref oracle export cases/
    sphref oracle check mypackage.sph:viscous_acceleration --cases cases/
    sphref oracle check --rhs mypackage.sph:rates --cases cases/
    sphref oracle check --results answers.npz --cases cases/ --class float32
    sphref oracle check --backend numba

Exit status: 0 every check passed (or the export was written), 1 some check
failed, 2 a bad option (one line on stderr, nothing written).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path
from typing import Any, Callable, NoReturn, Sequence

import numpy as np

from .. import backends
from .tolerance import CLASSES

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class _OneLineParser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _OneLineParser(prog="sphref oracle", description="Golden cases and a checker for SPH codes.")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_OneLineParser)
    export = commands.add_parser(
        "export",
        help="write the golden cases (NPZ per case) and manifest.json into DIR",
        description="Write the golden cases and DIR/manifest.json (hashes, meanings, units); "
        "the same bytes on every export.",
    )
    export.add_argument(
        "dir", type=Path, metavar="DIR", help="output directory (new, empty, or a previous export)"
    )
    check = commands.add_parser(
        "check",
        help="compare an implementation with the golden cases",
        description="Compare an implementation with the golden cases; one row per case and quantity.",
    )
    check.add_argument(
        "target",
        nargs="?",
        metavar="MODULE:CALLABLE",
        help="a viscous acceleration with the signature of sphref.viscosity.acceleration",
    )
    check.add_argument(
        "--rhs",
        metavar="MODULE:CALLABLE",
        help="a full right-hand side f(positions, velocities, masses, densities, *, h, eos, sound_speed, "
        "rho_ref, model, mu, xi) -> (drho_dt, acceleration)",
    )
    check.add_argument("--results", type=Path, metavar="FILE.npz", help="answers written by another program")
    check.add_argument(
        "--backend", choices=backends.BACKENDS, help="one of sphref's own backends (rhs cases)"
    )
    check.add_argument(
        "--cases", type=Path, metavar="DIR", help="an export to check against (default: build the cases now)"
    )
    check.add_argument(
        "--class",
        dest="tolerance_class",
        default="float64",
        metavar="{" + ",".join(CLASSES) + "}",
        help="tolerance class (default: float64)",
    )
    check.add_argument(
        "--require-all", action="store_true", help="with --results: a case without an answer fails"
    )
    return parser


def _import_target(option: str, spec: str) -> Callable[..., Any]:
    module_name, _, attribute = spec.partition(":")
    if not module_name or not attribute:
        raise ValueError(f"{option} must be MODULE:CALLABLE, got {spec!r}")
    try:
        target = getattr(importlib.import_module(module_name), attribute)
    except (ImportError, AttributeError) as error:
        raise ValueError(f"{option} {spec!r} cannot be loaded: {error}") from None
    if not callable(target):
        raise ValueError(f"{option} {spec!r} is not callable")
    return target  # type: ignore[no-any-return]  # getattr of a user module is Any


def _check(args: argparse.Namespace) -> int:
    from . import check, targets

    chosen = [args.target, args.rhs, args.results, args.backend]
    if sum(c is not None for c in chosen) != 1:
        print(
            "sphref oracle check: error: give exactly one of MODULE:CALLABLE, --rhs, --results, --backend",
            file=sys.stderr,
        )
        return EXIT_USAGE
    try:
        bound = check.bound_of(args.tolerance_class)
        if args.cases is not None:
            list(check.load_cases(args.cases))  # hashes first, before any target runs
        viscous = _import_target("MODULE:CALLABLE", args.target) if args.target else None
        rhs = _import_target("--rhs", args.rhs) if args.rhs else None
        results = None
        if args.results is not None:
            if not args.results.is_file():
                raise ValueError(f"--results {args.results}: no such file")
            with np.load(args.results, allow_pickle=False) as npz:
                results = {key: npz[key] for key in npz.files}
        if args.backend is not None:
            backends.require(args.backend)  # a missing dependency: one line
            name = args.backend

            def rhs(*a: Any, **k: Any) -> Any:
                return targets.backend_rates(name, *a, **k)

    except (ValueError, ImportError) as error:
        print(f"sphref oracle check: error: {error}", file=sys.stderr)
        return EXIT_USAGE

    def cases() -> Any:
        return check.load_cases(args.cases) if args.cases is not None else check.built_cases()

    if viscous is not None:
        rows = check.check_viscous(viscous, cases(), bound)
    elif rhs is not None:
        rows = check.check_rhs(rhs, cases(), bound)
    else:
        assert results is not None
        rows = check.check_results(results, cases(), bound, require_all=args.require_all)
    if not rows:
        print("sphref oracle check: error: no case was checked (no matching answers)", file=sys.stderr)
        return EXIT_FAILED
    print(check.table(rows))
    return EXIT_OK if all(r.passed for r in rows) else EXIT_FAILED


def main(argv: Sequence[str] | None = None) -> int:
    """``sphref oracle ...``; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    if args.command == "export":
        from .export import check_out_dir, export

        try:
            check_out_dir(args.dir)
        except ValueError as error:
            print(f"sphref oracle export: error: {error}", file=sys.stderr)
            return EXIT_USAGE
        manifest = export(args.dir)
        print(
            f"sphref oracle export: {len(manifest['cases'])} cases and {args.dir / 'manifest.json'} written"
        )
        return EXIT_OK
    if args.command == "check":
        return _check(args)
    parser.print_help()
    return EXIT_USAGE
