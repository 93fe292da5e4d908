"""Packaging beyond pyproject.toml: the package list, and the top-level ``static/`` folder (the
one copy of the web assets) shipped as package data ``app/static`` through a package-dir mapping,
which pyproject.toml cannot combine with automatic package discovery."""

from setuptools import find_packages, setup

setup(
    # every sub-package of the three is found; no list to keep in step
    packages=find_packages(include=["planner*", "robot*", "app*"]) + ["app.static"],
    package_dir={"app.static": "static"},
    package_data={"planner": ["*.json"], "app.static": ["**/*"]},  # every asset, whatever its kind
)
