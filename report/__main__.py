"""``python -m report <subcommand> --help``."""

from pipeline.process import exit_now, start_stage

if __name__ == "__main__":
    start_stage()  # before NumPy loads BLAS

from report.cli import main  # noqa: E402

if __name__ == "__main__":
    exit_now(main())
