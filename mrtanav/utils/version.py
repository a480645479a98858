"""The package version, readable without importing the package root (``mrtanav.__version__``
re-exports it; ``pyproject.toml`` states the same number, a test checks that they agree)."""

VERSION = "0.1.0"
