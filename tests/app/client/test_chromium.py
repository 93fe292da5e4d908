"""Chromium is found on PATH, whichever of its names it goes by, and its absence says how to install it."""

from __future__ import annotations

import os
import stat

import pytest

from app.client.chromium import NAMES, find_chromium
from app.client.exceptions import ChromiumNotFoundError


def _executable(folder, name):
    path = folder / name
    path.write_text("#!/bin/sh\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


def test_each_name_is_found_on_the_path_and_the_first_name_wins(tmp_path):
    for name in reversed(NAMES):  # a folder with the later names only, then the earlier ones too
        expected = _executable(tmp_path, name)
        assert find_chromium(str(tmp_path)) == str(expected)
    other = tmp_path / "later"
    other.mkdir()
    assert find_chromium(os.pathsep.join([str(other), str(tmp_path)])) == str(tmp_path / NAMES[0])


def test_no_chromium_is_an_error_naming_every_name_and_the_install_command(tmp_path):
    (tmp_path / NAMES[0]).write_text("not executable")
    with pytest.raises(ChromiumNotFoundError, match="apt-get install chromium") as info:
        find_chromium(str(tmp_path))
    assert all(name in str(info.value) for name in NAMES)
