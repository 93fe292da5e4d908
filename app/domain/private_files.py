"""Files and folders for the experimenter's eyes only: the study database, its WAL/SHM and backups
are created 0600 (SQLite gives the -wal and -shm files the database file's mode), a folder
prefteach creates 0700; a file or folder that already exists is left as it is.

Example:
    >>> import os, stat, tempfile
    >>> root = tempfile.mkdtemp()
    >>> folder = make_private_folders(os.path.join(root, "a", "b"))
    >>> create_private_file(os.path.join(folder, "study.sqlite"))
    >>> mode = lambda p: oct(stat.S_IMODE(os.stat(p).st_mode))
    >>> mode(os.path.join(folder, "study.sqlite")), mode(folder)
    ('0o600', '0o700')
"""

from __future__ import annotations

import os

FILE_MODE = 0o600  # participants' data: read and written by the experimenter's account only
FOLDER_MODE = 0o700


def create_private_file(path: str | os.PathLike[str]) -> None:
    """Create ``path`` empty with :data:`FILE_MODE` unless it exists (an empty file is a new SQLite database)."""
    try:
        os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, FILE_MODE))
    except FileExistsError:
        pass


def make_private_folders(path: str | os.PathLike[str]) -> str:
    """Create ``path`` and its missing parents, each :data:`FOLDER_MODE`; existing ones are not touched."""
    path = os.path.abspath(path)
    missing = []
    head = path
    while not os.path.isdir(head):
        missing.append(head)
        head = os.path.dirname(head)
    for folder in reversed(missing):
        try:
            os.mkdir(folder, FOLDER_MODE)
        except FileExistsError:  # made meanwhile by another process
            pass
    return path
