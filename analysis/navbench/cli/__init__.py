"""The navbench command line: one module per command group, built from the registry."""
