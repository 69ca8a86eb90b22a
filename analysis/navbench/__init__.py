"""navbench: RoboCup SSL navigation benchmark (runner and analysis)."""

__version__ = "0.1.0"
