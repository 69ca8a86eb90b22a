"""`python -m navbench COMMAND ...`: the one entry point of the package (cli/main.py)."""

import sys

from navbench.cli.main import main

sys.exit(main())
