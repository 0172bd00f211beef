"""``python -m report <subcommand> --help``."""

from report.cli import main

if __name__ == "__main__":
    from pipeline.process import exit_now

    exit_now(main())
