"""Package discovery that pyproject.toml cannot express: every pyliggghts subpackage plus the
top-level grammar/ directory, installed as pyliggghts.grammar (see package-dir in pyproject.toml)."""

from setuptools import find_packages, setup

setup(packages=find_packages(include=["pyliggghts", "pyliggghts.*"]) + ["pyliggghts.grammar"])
