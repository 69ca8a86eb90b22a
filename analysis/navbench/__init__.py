"""navbench: RoboCup SSL navigation benchmark.

- ``navbench.analysis``: recorded runs (LCM logs) -> DataFrames -> metrics -> tables and
  figures; needs no C++ build;
- ``navbench.experiments``: runs of the C++ processes on private LCM buses (run, matrix,
  replay, soak, fuzz, bench, calibrate);
- ``navbench.scenarios``: the seeded scenario generator;
- ``navbench.cli``: the command line, ``python -m navbench COMMAND``.
"""

__version__ = "0.1.0"
