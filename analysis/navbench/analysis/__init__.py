"""Analysis of recorded runs: logs -> DataFrames -> metrics -> tables and plots.

Usable with no C++ build: the message types come from the build when there is one, else
they are generated from the package's .lcm files (messages.py). The pipeline shared by
the CLI and notebooks is ``pipeline.analyse`` (paths in, one task table out);
``report.build`` adds the tables and figures.

    from navbench.analysis import pipeline, tables
    runs, analysis = pipeline.analyse(["runs/demo"])
    tables.table2(analysis.tasks)
"""
