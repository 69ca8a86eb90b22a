"""Experiments: runs of the C++ processes on private LCM buses, and what drives them.

runner (one run: spec, prepare, launch, supervise, blame, faults, manifest), session (a
lockstep session with navbench-record), matrix (many runs on dask), replay, soak, fuzz,
bench and calibrate; bus, processes and quiet are the isolated bus and its processes.
"""
