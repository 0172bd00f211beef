"""``python -m report <subcommand> --help``."""

from pipeline.process import exit_now, one_blas_thread, rare_collections

if __name__ == "__main__":
    rare_collections()
    one_blas_thread()  # before NumPy loads BLAS

from report.cli import main  # noqa: E402

if __name__ == "__main__":
    exit_now(main())
