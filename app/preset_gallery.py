"""File > New from Preset: a gallery of the presets of :mod:`fogcore.presets` with their thumbnails.

The thumbnails are PNGs under ``scenes/presets/`` rendered by the project's renderer over the bundled
countryside (``scripts/preset_thumbnails.py`` makes them). The chosen preset is fitted to the open
scene by the main window (:func:`fogcore.presets.instantiate`).
"""
from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import QIcon, QPixmap
from PySide6.QtWidgets import QDialog, QDialogButtonBox, QLabel, QListView, QListWidget, QListWidgetItem, QVBoxLayout

from fogcore.presets import PRESETS

THUMBNAILS = Path(__file__).resolve().parent.parent / "scenes" / "presets"
THUMBNAIL_SIZE = QSize(240, 150)


def thumbnail_path(name: str) -> Path:
    """The PNG the gallery shows for preset ``name``."""
    return THUMBNAILS / f"{name}.png"


class PresetGallery(QDialog):
    """Pick a preset: a grid of thumbnails, the selected one's summary below; double-click or OK picks."""

    def __init__(self, scene_label: str, parent=None):
        super().__init__(parent)
        self.setWindowTitle("New from preset")
        layout = QVBoxLayout(self)
        intro = QLabel(f"Start a new design from a ready-made fog, fitted to {scene_label}.")
        intro.setWordWrap(True)
        layout.addWidget(intro)
        self.list = QListWidget()
        self.list.setViewMode(QListView.IconMode)
        self.list.setIconSize(THUMBNAIL_SIZE)
        self.list.setGridSize(THUMBNAIL_SIZE + QSize(24, 40))
        self.list.setResizeMode(QListView.Adjust)
        self.list.setMovement(QListView.Static)
        self.list.setWordWrap(True)
        self.list.setToolTip("The presets, rendered over the bundled countryside; double-click one to start from it")
        for preset in PRESETS.values():
            item = QListWidgetItem(QIcon(QPixmap(str(thumbnail_path(preset.name)))), preset.title)
            item.setData(Qt.UserRole, preset.name)
            item.setToolTip(preset.summary)
            self.list.addItem(item)
        self.list.setMinimumSize(3 * (THUMBNAIL_SIZE.width() + 24) + 30, 2 * (THUMBNAIL_SIZE.height() + 40) + 20)
        self.list.itemDoubleClicked.connect(lambda _item: self.accept())
        self.list.currentItemChanged.connect(lambda item, _old: self._show_summary(item))
        layout.addWidget(self.list, 1)
        self.summary = QLabel()
        self.summary.setWordWrap(True)
        layout.addWidget(self.summary)
        buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
        buttons.button(QDialogButtonBox.Ok).setToolTip("Open the selected preset as a new, unsaved design")
        buttons.button(QDialogButtonBox.Cancel).setToolTip("Keep the current design")
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)
        self.list.setCurrentRow(0)

    def _show_summary(self, item) -> None:
        if item is not None:
            preset = PRESETS[item.data(Qt.UserRole)]
            self.summary.setText(f"<b>{preset.title}</b>: {preset.summary} (<tt>{preset.name}</tt>)")

    def chosen(self) -> str | None:
        """The selected preset's name (None when nothing is selected)."""
        item = self.list.currentItem()
        return None if item is None else item.data(Qt.UserRole)
