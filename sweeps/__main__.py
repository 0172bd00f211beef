from pipeline.process import exit_now, start_stage

start_stage()  # before NumPy loads BLAS

from sweeps.cli import main  # noqa: E402

exit_now(main())
