"""Command line of the dynamics stage: ``python -m dynamics <subcommand> --help``."""

from __future__ import annotations

import argparse
import importlib
import sys

#: The module implementing each subcommand. Only that module is imported for a run (the
#: integrator's numba kernels are not loaded for a modal table, and a rule's code inputs,
#: the import closure of its command, stay narrow).
COMMAND_MODULES = {
    name: "dynamics.cli"
    for name in (
        "modal",
        "modal-table",
        "modal-frf",
        "campbell",
        "compare",
        "survey",
        "steady",
        "steady-turn",
        "periodic",
        "poincare-run",
        "kv-figure",
    )
}
#: Input errors (exit status 2, the message only), by the module defining them.
INPUT_ERRORS = {
    "pipeline.config": "ConfigError",
    "dynamics.modal": "TableError",
    "dynamics.rig": "RigError",
    "dynamics.meshtable": "MeshTableError",
    "formats.pair": "PairFileError",
    "formats.table": "ContractError",
}


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``dynamics`` argument parser: every subcommand, or only ``command``'s module's."""
    parser = argparse.ArgumentParser(prog="python -m dynamics", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    names = [COMMAND_MODULES[command]] if command in COMMAND_MODULES else COMMAND_MODULES.values()
    for name in dict.fromkeys(names):
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen subcommand; bad input exits with status 2."""
    from pipeline.config import ConfigError

    argv = sys.argv[1:] if argv is None else argv
    first = next((a for a in argv if not a.startswith("-")), None)
    args = build_parser(first).parse_args(argv)
    # the input errors of the modules loaded for this subcommand (importing the others
    # only to name their exceptions would load them for every run)
    try:
        return int(args.func(args) or 0)
    except Exception as err:
        integration = sys.modules.get("dynamics.integrator")
        if integration is not None and isinstance(err, integration.IntegrationError):
            print(f"error: {err}", file=sys.stderr)
            return 1
        errors = (ConfigError, FileNotFoundError) + tuple(
            getattr(sys.modules[mod], name)
            for mod, name in INPUT_ERRORS.items()
            if mod in sys.modules
        )
        if not isinstance(err, errors):
            raise
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    from pipeline.process import exit_now, start_stage

    start_stage()  # before NumPy loads BLAS (the subcommand's module imports it)
    exit_now(main())
