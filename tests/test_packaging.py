"""What prefteach declares is what it is: its dependencies, its licence and citation, and the wheel it builds."""

from __future__ import annotations

import ast
import email
import importlib.metadata
import re
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
RUNTIME_PACKAGES = ("app", "robot", "planner")
# used at run time without an import of ours: trimesh reads the Panda's .dae visuals through pycollada
USED_INDIRECTLY = {"pycollada"}


def _name(requirement: str) -> str:
    """The normalised distribution name of a requirement string (``"viser==1.1.1"`` → ``"viser"``)."""
    name = re.match(r"[A-Za-z0-9._-]+", requirement)
    assert name, requirement
    return re.sub(r"[-_.]+", "-", name.group(0)).lower()


def _imported_owners(packages: tuple[str, ...]) -> list[set[str]]:
    """For each third-party module that a file of ``packages`` imports, the distributions that provide it.

    (One module can have several: ``mujoco`` is in mujoco, mujoco-core and mujoco-studio.)
    """
    modules: set[str] = set()
    for package in packages:
        for path in (ROOT / package).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.Import):
                    modules.update(alias.name.partition(".")[0] for alias in node.names)
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    modules.add(node.module.partition(".")[0])
    owners = importlib.metadata.packages_distributions()
    third_party = modules - set(sys.stdlib_module_names) - {"app", "robot", "planner", "tests"}
    return [{_name(dist) for dist in owners.get(module, [module])} for module in sorted(third_party)]


def _undeclared(packages: tuple[str, ...], allowed: set[str]) -> list[set[str]]:
    return [dists for dists in _imported_owners(packages) if not dists & allowed]


DECLARED = {_name(r) for r in PYPROJECT["project"]["dependencies"]}
EXTRAS = {name: {_name(r) for r in reqs} for name, reqs in PYPROJECT["project"]["optional-dependencies"].items()}


def test_every_runtime_dependency_is_imported_and_every_import_is_declared():
    imported = set().union(*_imported_owners(RUNTIME_PACKAGES))
    assert DECLARED - imported == USED_INDIRECTLY, "declared but never imported by app/robot/planner"
    # franky (the real-arm extra) is imported only when an arm is connected
    assert not _undeclared(RUNTIME_PACKAGES, DECLARED | EXTRAS["franka"]), "imported but not declared"
    assert "msgspec" in DECLARED and "msgpack" not in DECLARED and "example-robot-data" not in DECLARED


def test_the_test_tools_are_only_in_the_test_extra():
    assert {"pytest", "playwright", "mypy", "ruff", "franky-sim"} <= EXTRAS["test"]
    assert not DECLARED & EXTRAS["test"]
    assert not _undeclared(("tests", "scripts"), DECLARED | EXTRAS["test"]), "tests import an undeclared package"


def test_licence_and_citation_agree_with_pyproject():
    project = PYPROJECT["project"]
    assert project["license"] == "Apache-2.0" and project["requires-python"] == ">=3.11"
    assert (ROOT / "LICENSE").read_text().lstrip().startswith("Apache License\n")
    citation = (ROOT / "CITATION.cff").read_text()
    assert re.search(r"^cff-version: 1\.2\.0$", citation, re.M)
    assert re.search(rf"^license: {re.escape(project['license'])}$", citation, re.M)
    assert 'value: "arXiv:2301.10528"' in citation and "Separated Path and Velocity Preferences" in citation


@pytest.mark.slow
def test_the_wheel_carries_the_licence_the_panda_the_web_assets_and_the_type_markers(tmp_path):
    build = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(tmp_path)]
    subprocess.run([*build, str(ROOT)], check=True, capture_output=True)
    (wheel,) = tmp_path.glob("prefteach-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        (metadata_name,) = [n for n in names if n.endswith(".dist-info/METADATA")]
        metadata = email.message_from_bytes(archive.read(metadata_name))
    assert metadata["License-Expression"] == "Apache-2.0"
    licence_files = {"LICENSE", "robot/assets/panda/LICENSE", "robot/assets/panda/NOTICE"}
    assert licence_files <= set(metadata.get_all("License-File"))
    assert metadata["Author"] == "the prefteach developers" and metadata["Requires-Python"] == ">=3.11"
    assert not any(_name(r) == "example-robot-data" for r in metadata.get_all("Requires-Dist"))
    shipped = {str(p.relative_to(ROOT)) for p in (ROOT / "robot" / "assets").rglob("*") if p.is_file()}
    assert len(shipped) == 22 and shipped <= names  # 20 model files, LICENSE, NOTICE
    static = {"app/" + str(p.relative_to(ROOT)) for p in (ROOT / "static").rglob("*") if p.is_file()}
    assert static and static <= names
    studies = {"app/" + str(p.relative_to(ROOT)) for p in (ROOT / "studies").rglob("*") if p.is_file()}
    assert "app/studies/paper.toml" in studies and studies <= names  # the default study of prefteach serve
    assert {"planner/py.typed", "robot/py.typed"} <= names
