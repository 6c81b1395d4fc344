"""The environment variables the editor reads, all here (no Qt).

``FOGDESIGN_CONFIG_DIR``    a folder for the editor's settings (``editor.ini``) instead of
                            Qt's per-user store (tests and the screenshot script use one).
``FOGDESIGN_RECOVERY_DIR``  the folder of the autosaved recovery files instead of
                            ~/.local/share/fogdesign/recovery.

(fogcore's CLI reads ``FOGDESIGN_DEBUG`` itself: fogcore never imports the editor.)
"""
from __future__ import annotations

import os
from pathlib import Path

CONFIG_DIR = "FOGDESIGN_CONFIG_DIR"
RECOVERY_DIR = "FOGDESIGN_RECOVERY_DIR"


def _folder(name: str) -> Path | None:
    value = os.environ.get(name)
    return Path(value) if value else None


def config_dir() -> Path | None:
    """The settings folder the environment names, or None (Qt's per-user store)."""
    return _folder(CONFIG_DIR)


def recovery_dir() -> Path | None:
    """The recovery folder the environment names, or None (the per-user data folder)."""
    return _folder(RECOVERY_DIR)
