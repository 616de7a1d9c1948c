"""Command line: ``sphref run SCENE [options]`` and ``sphref reproduce [options]``.

Options of ``run SCENE`` are generated from the scene's ``Params`` dataclass
(:mod:`sphref.scenes._base`): one ``--name`` per field with its units, help and
default, so a scene added later gets its CLI for free. The scene is
validated and built once, and the output directory checked, before anything
is written; a bad value prints one
line on stderr and exits with status 2 (no traceback, nothing written). A
run that blows up prints its one-line reason and exits with status 1, keeping
what it wrote.

``sphref reproduce ...`` hands its arguments to :func:`sphref.reproduce.main`;
``sphref sweep ...`` and ``sphref chart ...`` to :func:`sphref.sweep.cli.main`.

Commands::

    sphref run lamb-oseen --out runs/lamb-oseen
    sphref run lamb-oseen --domain square --dx 0.2 --viscous-term monaghan --out runs/lo-sq
    sphref run lamb-oseen --help
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import NoReturn, Sequence

from . import __version__, backends

#: Exit statuses.
EXIT_OK, EXIT_BLOW_UP, EXIT_USAGE = 0, 1, 2


class _OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr, status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _add_scene_options(parser: argparse.ArgumentParser, params_type: type) -> None:
    defaults = params_type()
    for f in dataclasses.fields(params_type):
        meta = f.metadata
        default = getattr(defaults, f.name)
        units = f" [{meta['units']}]" if meta.get("units") else ""
        help_text = f"{meta.get('help', '')}{units} (default: {default})"
        option = "--" + f.name.replace("_", "-")
        if isinstance(default, bool):
            parser.add_argument(
                option, dest=f.name, action=argparse.BooleanOptionalAction, default=default, help=help_text
            )
            continue
        kind = int if isinstance(default, int) else float if isinstance(default, float) else str
        choices = meta.get("choices")
        metavar = "{" + ",".join(choices) + "}" if choices else kind.__name__.upper()
        parser.add_argument(
            option,
            dest=f.name,
            type=kind,
            default=default,
            metavar=metavar,
            help=help_text + (f"; one of {', '.join(choices)}" if choices else ""),
        )


def build_parser() -> argparse.ArgumentParser:
    """The full parser: ``run`` with one sub-parser per registered scene."""
    from . import scenes

    parser = _OneLineParser(prog="sphref", description=__doc__.split("\n\n")[0])
    parser.add_argument("--version", action="version", version=f"sphref {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_OneLineParser)
    run = commands.add_parser(
        "run",
        help="run one scene and write its outputs",
        description="Run one scene (docs/scenes.md) and write config.json, "
        "timeseries.csv, snapshots.npz and max_speed.png.",
    )
    scene_parsers = run.add_subparsers(dest="scene", metavar="SCENE", parser_class=_OneLineParser)
    for name, scene in sorted(scenes.SCENES.items()):
        sp = scene_parsers.add_parser(
            name,
            help=scene.summary,
            description=scene.summary,
        )
        _add_scene_options(sp, scene.Params)
        sp.add_argument(
            "--out", default=f"runs/{name}", metavar="DIR", help=f"output directory (default: runs/{name})"
        )
        sp.add_argument(
            "--force", action="store_true", help="write into --out even if it is not empty (default: refuse)"
        )
        sp.add_argument(
            "--no-progress",
            dest="progress",
            action="store_false",
            help="no progress bar (default: show it on stderr)",
        )
        sp.add_argument(
            "--backend",
            choices=backends.BACKENDS,
            default=backends.DEFAULT,
            help="implementation of the right-hand side: numpy (tuned, the default) or "
            "reference (the plain transcription of the equations, slower); they agree "
            f"to round-off (default: {backends.DEFAULT})",
        )
    # `sphref reproduce ...` is handed to sphref.reproduce.main(argv) before parsing;
    # it is listed here so that `sphref --help` shows it
    commands.add_parser(
        "reproduce",
        help="reproduce the paper's tables and figures (dispatches to sphref.reproduce)",
        add_help=False,
    )
    for name, text in (
        ("sweep", "run a sweep of scene runs on an executor (dispatches to sphref.sweep)"),
        ("chart", "work-precision charts and stability maps of a sweep (dispatches to sphref.sweep)"),
    ):
        commands.add_parser(name, help=text, add_help=False)
    return parser


def _run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from . import scenes
    from .scenes._base import prepare_out_dir

    scene = scenes.get(args.scene)
    names = [f.name for f in dataclasses.fields(scene.Params)]
    try:
        params = scene.Params(**{n: getattr(args, n) for n in names})
        setup = scenes.prepare(scene, params)  # layout-level errors surface before anything is written
        prepare_out_dir(args.out, overwrite=args.force)
    except ValueError as error:
        print(f"sphref run {args.scene}: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    result = scenes.run_scene(
        scene, params, args.out, setup=setup, progress=args.progress, overwrite=True, backend=args.backend
    )
    if result.blow_up is not None:
        print(f"sphref run {args.scene}: {result.blow_up} (outputs so far in {args.out})", file=sys.stderr)
        return EXIT_BLOW_UP
    print(
        f"sphref run {args.scene}: done, t={result.t:g} in {result.steps} steps, "
        f"{result.wall_seconds:.1f} s; outputs in {args.out}"
    )
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sphref`` console script; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["reproduce"]:
        from . import reproduce

        return int(reproduce.main(argv[1:]) or 0)
    if argv[:1] in (["sweep"], ["chart"]):
        from .sweep import cli as sweep_cli

        return sweep_cli.main(argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    if args.command == "run":
        if args.scene is None:
            parser.exit(EXIT_USAGE, "sphref run: error: name a scene (see sphref run --help)\n")
        return _run(args, parser)
    return EXIT_USAGE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
