"""Scenario generation: coach scenarios drawn from the thesis's Table 1 (scenarios/README.md).

model (Table 1, parameters, content) -> draws (moment-matched distributions) and space
(field and feasibility) -> generate (one scenario from a seed) -> files (YAML, the
committed presets); realised says what a file's tasks realise.
"""
