from pipeline.process import exit_now, one_blas_thread, rare_collections

rare_collections()
one_blas_thread()  # before NumPy loads BLAS

from sweeps.cli import main  # noqa: E402

exit_now(main())
