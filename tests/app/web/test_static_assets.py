"""The web assets are found however prefteach is installed, from the one static/ folder."""

from __future__ import annotations

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from app.web.exceptions import StaticAssetsNotFoundError
from app.web.gui.assets import static_dir

ROOT = Path(__file__).resolve().parents[3]


def test_a_regular_install_ships_every_asset_and_reads_its_own_copy(tmp_path):
    src, site = tmp_path / "src", tmp_path / "site"
    # what pyproject.toml builds from: the packages, the force-included folders, the licence files
    for name in ("app", "planner", "robot", "static", "studies"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, src / name)
    # a wheel, built by the project's own build backend, unpacked as pip would install it
    subprocess.run(
        [sys.executable, "-m", "hatchling", "build", "-t", "wheel", "-d", str(tmp_path / "dist")],
        cwd=src,
        check=True,
        capture_output=True,
    )
    (wheel,) = (tmp_path / "dist").glob("prefteach-*.whl")
    zipfile.ZipFile(wheel).extractall(site)
    assets = sorted(p.relative_to(ROOT / "static") for p in (ROOT / "static").rglob("*") if p.is_file())
    shipped = sorted(
        p.relative_to(site / "app" / "static") for p in (site / "app" / "static").rglob("*") if p.is_file()
    )
    assert assets and shipped == assets
    # the installed copy, imported from elsewhere (no checkout beside it), finds its own assets
    probe = "from app.web.gui.assets import static_dir, help_text; print(static_dir()); help_text('welcome')"
    out = subprocess.run(
        [sys.executable, "-c", probe],
        cwd=tmp_path,
        env={"PYTHONPATH": str(site)},
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    assert Path(out) == site / "app" / "static"


def test_a_checkout_reads_the_repository_folder():
    assert static_dir() == ROOT / "static"


def test_missing_assets_are_an_error_naming_every_folder_and_the_fix(tmp_path):
    empty = (tmp_path / "a", tmp_path / "b")
    (tmp_path / "b").mkdir()  # a folder called static that is not ours does not count
    with pytest.raises(StaticAssetsNotFoundError, match="pip install") as info:
        static_dir(empty)
    assert all(str(p) in str(info.value) for p in empty)
