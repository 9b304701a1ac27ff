"""The ``gearpair`` command line: a thin layer over the public API.

Each command lives in its own module with ``register(subparsers)``, which adds its parser
and sets ``run`` (a function of the parsed arguments returning the exit status). Only
argparse is imported at start-up, so ``gearpair --help`` is instant; numba and the kernels
load when a command runs. Bad input ends with one line on stderr and exit status 2; a
solver that fails, with its message and exit status 1.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from .options import Parser, UsageError

# The command modules, in the order `gearpair --help` lists them.
COMMAND_MODULES = ("simulate", "periodic", "dynamics", "presets")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="gearpair",
        description="Nonlinear dynamics of a gear pair with backlash and periodic mesh stiffness "
        "(Theodossiades & Natsiavas, J. Sound Vib. 229(2), 2000).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(f".{name}", __name__).register(sub)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings (e.g. a parameter outside a method's assumptions) as one line on stderr."""
    print(f"gearpair: warning: {' '.join(str(message).split())}", file=sys.stderr)


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        with warnings.catch_warnings():
            # Overflow warnings of a diverging solve would add lines; its message says it all.
            warnings.simplefilter("ignore", RuntimeWarning)
            warnings.showwarning = _one_line_warning
            return args.run(args)
    except (UsageError, ValueError, OSError) as exc:
        message = " ".join(str(exc).split())
        print(message if message.startswith("gearpair") else f"gearpair: error: {message}", file=sys.stderr)
        return 2
    except RuntimeError as exc:  # a solver that failed (IntegrationError, ShootingError, ...)
        print(f"gearpair: {' '.join(str(exc).split())}", file=sys.stderr)
        return 1
