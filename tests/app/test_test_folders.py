"""The app tests never write into a developer's own settings or recovery folders, and leave no temp folder."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_tests_ignore_the_developers_folders_and_clean_up(tmp_path):
    mine = {"FOGDESIGN_CONFIG_DIR": tmp_path / "my-config", "FOGDESIGN_RECOVERY_DIR": tmp_path / "my-recovery"}
    temp = tmp_path / "temp"
    temp.mkdir()
    env = dict(os.environ, PYTHONPATH=str(ROOT), TMPDIR=str(temp), **{k: str(v) for k, v in mine.items()})
    # a window test (it saves the window layout on close) and a recovery test (it autosaves)
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--basetemp",
                          str(tmp_path / "base"),
                          "tests/app/test_files.py::test_window_layout_is_kept_between_sessions",
                          "tests/app/test_files.py::test_autosave_and_recovery"],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "2 passed" in run.stdout
    assert not any(p.exists() for p in mine.values())  # nothing written into the developer's folders
    assert [p.name for p in temp.iterdir()] == []      # the tests' own folder removed
