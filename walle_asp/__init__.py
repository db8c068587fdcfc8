"""walle-asp: learn, check and use the rules of an environment as answer set programs."""

__version__ = "0.1.0"
