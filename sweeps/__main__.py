from pipeline.process import exit_now
from sweeps.cli import main

exit_now(main())
