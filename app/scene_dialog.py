"""File > Open Scene's file dialog, with the mesh's up axis chosen beside the file (as ``--up``).

A mesh from CAD, or most STL and PLY files, is z up (its ground is the xy plane); the fog lives in a
y-up world. The dialog's "Up axis" box is the command line's ``--up``: the file's own (y, or a scene
JSON's ``"up"``; no ``--up``), y or z (overriding a scene JSON's). The window remembers the last
choice for the next dialog, as Blender's importers keep their last settings.
"""
from __future__ import annotations

from PySide6.QtWidgets import QComboBox, QFileDialog, QLabel

#: (box label, the ``up`` given to fogcore.scene.load_scene) in the box's order
UP_CHOICES = (("The file's own (y; a scene JSON's \"up\")", None),
              ("Y up (glTF, most 3D tools)", "y"),
              ("Z up (CAD, most STL and PLY)", "z"))


class SceneFileDialog(QFileDialog):
    """An open-file dialog for a scene JSON or a mesh, with an "Up axis" box under the file name.

    Qt's own dialog (not the platform's), as a platform dialog takes no extra box."""

    def __init__(self, parent, folder: str, name_filter: str, up: str | None = None):
        super().__init__(parent, "Open scene", folder, name_filter)
        self.setOption(QFileDialog.DontUseNativeDialog)
        self.setFileMode(QFileDialog.ExistingFile)
        self.setAcceptMode(QFileDialog.AcceptOpen)
        self.up_box = QComboBox()
        for label, value in UP_CHOICES:
            self.up_box.addItem(label, value)
        self.up_box.setCurrentIndex(max(0, self.up_box.findData(up)) if up is not None else 0)
        self.up_box.setToolTip("Which axis of the mesh file points up; z turns a z-up mesh to the y-up world "
                               "the fog lives in (the command line's --up)")
        layout = self.layout()                  # Qt's dialog: a grid, its file-type row last
        row = layout.rowCount()
        label = QLabel("Up axis:")
        label.setBuddy(self.up_box)
        layout.addWidget(label, row, 0)
        layout.addWidget(self.up_box, row, 1)

    @property
    def up(self) -> str | None:
        """The chosen up axis: "y", "z", or None for the file's own."""
        return self.up_box.currentData()


def choose_scene(parent, folder: str, name_filter: str, up: str | None) -> tuple[str, str | None] | None:
    """(path, up axis) of the scene the user picks in a :class:`SceneFileDialog` starting on ``up``;
    None when cancelled."""
    dialog = SceneFileDialog(parent, folder, name_filter, up)
    if not dialog.exec() or not dialog.selectedFiles():
        return None
    return dialog.selectedFiles()[0], dialog.up
