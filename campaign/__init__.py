"""Parameter-sweep campaigns of LIGGGHTS grain-bed impact simulations."""

__version__ = "0.2.0"
"""The one place the version is set: pyproject.toml reads it, statepoints and `campaign --version` report it."""
