"""The editor's settings store, for the window and the modules it builds (export folders, cells)."""
from __future__ import annotations

from PySide6.QtCore import QSettings

from . import environment


def settings() -> QSettings:
    """editor.ini in the folder ``FOGDESIGN_CONFIG_DIR`` names, else Qt's per-user store."""
    folder = environment.config_dir()
    if folder is not None:
        return QSettings(str(folder / "editor.ini"), QSettings.IniFormat)
    return QSettings("fogdesign", "editor")
