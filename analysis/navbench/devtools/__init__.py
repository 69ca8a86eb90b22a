"""Tools for navbench's own code, not for experiments: the linters (lint.py) and the size
limits of the house style (sizes.py)."""
