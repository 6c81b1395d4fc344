"""Files written whole or not at all: a hidden temporary beside the target, then a rename.

Shared by every writer of a file the user names (designs, volume bakes, shader exports, PNG renders
and recorded frames). A temporary gets the mode a plain ``open()`` would give under the umask
(``mkstemp`` makes files only the owner reads, and the mode survives the rename), or, replacing a
file, that file's mode.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path


def usual_mode(path) -> None:
    """The permissions a plain ``open()`` would have given ``path``."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(path, 0o666 & ~mask)


def temporary_beside(folder, prefix: str, suffix: str) -> Path:
    """A fresh file ``<prefix>XXXX<suffix>`` in ``folder`` (the target's own, so the rename is atomic;
    a prefix starting with '.' hides it), with :func:`usual_mode`."""
    fd, path = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=folder)
    os.close(fd)
    usual_mode(path)
    return Path(path)


def write_whole(target, write, durable: bool = False) -> None:
    """``write(stream)`` into a temporary beside ``target`` (binary), then renamed to it: a failed
    write leaves what was there before and no temporary. Replacing a file keeps its permissions.
    ``durable``: the data reaches the disk (fsync) before the rename, so a crash of the machine
    cannot leave an empty file under the name (a design; not every recorded frame)."""
    target = Path(target)
    temp = temporary_beside(target.parent, f".{target.stem}-", target.suffix)
    try:
        with open(temp, "wb") as stream:
            write(stream)
            if durable:
                stream.flush()
                os.fsync(stream.fileno())
        if target.exists():
            os.chmod(temp, target.stat().st_mode & 0o777)
        os.replace(temp, target)
    except BaseException:
        temp.unlink(missing_ok=True)
        raise
