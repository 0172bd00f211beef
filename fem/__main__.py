from pipeline.process import exit_now, start_stage

start_stage()  # before NumPy loads BLAS: the dense solves are tiny, the cores shared

from fem.cli import main  # noqa: E402

exit_now(main())
