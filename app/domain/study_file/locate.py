"""Where the shipped study files are: ``studies/`` of a checkout, or ``app/studies`` of a wheel
(pyproject's force-include copies the one folder there).

Example:
    >>> paper_study_path().name
    'paper.toml'
"""

from __future__ import annotations

from pathlib import Path

from app.domain.exceptions import StudyFileError

_APP = Path(__file__).resolve().parents[2]  # app/ (this file is app/domain/study_file/locate.py)
# installed first: an installed copy must never read a stray checkout next to site-packages
STUDIES_CANDIDATES = (_APP / "studies", _APP.parent / "studies")
PAPER = "paper.toml"  # the paper's study: the default of `prefteach serve`


def studies_dir(candidates: tuple[Path, ...] = STUDIES_CANDIDATES) -> Path:
    """The first candidate folder that holds the paper's study file."""
    for folder in candidates:
        if (folder / PAPER).is_file():
            return folder
    tried = ", ".join(str(c) for c in candidates)
    raise StudyFileError(PAPER, "", f"the shipped study files are missing (looked in {tried}); reinstall prefteach")


def paper_study_path() -> Path:
    """The paper's study file shipped with the app."""
    return studies_dir() / PAPER
