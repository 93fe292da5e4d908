"""Reading a study file: TOML text → :class:`StudyFile`, every mistake one :class:`StudyFileError`
that names the key path (``parts[2].scenes``) and what is wrong there.

Example:
    >>> study = parse_study('title = "t"\\nparts = [{kind = "familiarisation", id = "intro"}]\\n'
    ...     '[scenes.a]\\nbuiltin = "scenario-1"\\n[conditions.c]\\n', "mine.toml")
    >>> study.title, list(study.scenes)
    ('t', ['a'])
    >>> parse_study('title = 3', "bad.toml")
    Traceback (most recent call last):
    ...
    app.domain.exceptions.StudyFileError: study file bad.toml: title: expected a string, got an integer
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path
from typing import Any, TypeVar

import msgspec

from app.domain.exceptions import StudyFileError
from app.domain.study_file.checks import check_study
from app.domain.study_file.schema import Condition, GivenPreferences, LikertItem, Scene, StudyFile

T = TypeVar("T")
_NAMED: dict[str, type[msgspec.Struct]] = {
    "scenes": Scene,
    "conditions": Condition,
    "items": LikertItem,
    "given": GivenPreferences,
}  # name -> entry

_AT = re.compile(r"^(?P<what>.*?)(?: - at `\$(?P<path>[^`]*)`)?$", re.S)
_WORDS = {"str": "a string", "int": "an integer", "float": "a number", "bool": "true or false",
          "array": "a list", "object": "a table", "null": "nothing"}  # fmt: skip


def load_study(path: str | Path) -> StudyFile:
    """Read and check the study file at ``path``; a missing or unreadable file is a StudyFileError too."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise StudyFileError(str(path), "", "does not exist; give the path of a .toml study file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise StudyFileError(str(path), "", f"cannot be read: {exc}") from None
    return parse_study(text, str(path))


def parse_study(text: str, path: str) -> StudyFile:
    """Decode ``text`` (TOML) into a checked :class:`StudyFile`; ``path`` only names it in errors."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise StudyFileError(path, "", f"is not valid TOML: {exc}") from None
    for field, kind in _NAMED.items():  # msgspec names a bad table entry "[...]": try each by its name
        entries = doc.get(field)
        for name, value in entries.items() if isinstance(entries, dict) else ():
            _convert(value, kind, f"{field}.{name}", path)
    study = _convert(doc, StudyFile, "", path)
    check_study(study, path)
    return study


def _convert(value: Any, kind: type[T], key: str, path: str) -> T:
    try:
        return msgspec.convert(value, kind)
    except msgspec.ValidationError as exc:
        inner, problem = _explain(str(exc))
        raise StudyFileError(path, _join(key, inner) if inner else key, problem) from None


def _explain(message: str) -> tuple[str, str]:
    """msgspec's "Expected `int`, got `str` - at `$.items.x.scale`" as ("items.x.scale", "expected …")."""
    match = _AT.match(message)
    what, key = (match.group("what"), (match.group("path") or "").lstrip(".")) if match else (message, "")
    if m := re.match(r"Object contains unknown field `(.+)`", what):
        return _join(key, m.group(1)), "unknown key (docs/study-file.md lists every key)"
    if m := re.match(r"Object missing required field `(.+)`", what):
        return _join(key, m.group(1)), "is required but missing"
    if m := re.match(r"Expected `(.+?)`, got `(.+?)`", what):
        expected = " or ".join(_WORDS.get(w, w) for w in re.split(r" \| ", m.group(1)))
        return key, f"expected {expected}, got {_WORDS.get(m.group(2), m.group(2))}"
    if m := re.match(r"Invalid (?:enum )?value (.+)", what):
        return key, f"{m.group(1)} is not one of the allowed values (docs/study-file.md lists them)"
    return key, what[:1].lower() + what[1:]


def _join(key: str, name: str) -> str:
    return f"{key}.{name}" if key and not name.startswith("[") else key + name
