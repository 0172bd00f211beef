import os

# One BLAS/OpenMP thread per job: the dense solves are tiny and the 2 cores are
# shared by parallel Snakemake jobs (oversubscribed BLAS threads spin and cost 10-50x).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from fem.cli import main  # noqa: E402
from pipeline.process import exit_now  # noqa: E402

exit_now(main())
