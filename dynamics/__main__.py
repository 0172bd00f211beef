"""Command line of the dynamics stage: ``python -m dynamics <subcommand> --help``."""

from __future__ import annotations

import argparse
import sys

from dynamics import campbell, compare, modal, runs
from dynamics.modal import TableError
from dynamics.rig import RigError
from pipeline.config import ConfigError


def build_parser() -> argparse.ArgumentParser:
    """The ``dynamics`` argument parser with every stage subcommand."""
    parser = argparse.ArgumentParser(prog="python -m dynamics", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    modal.register(sub)
    campbell.register(sub)
    runs.register(sub)
    compare.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen subcommand; bad input exits with status 2."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (RigError, ConfigError, TableError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
