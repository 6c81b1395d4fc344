"""Help > Quick start: the five steps from an empty design to an exported fog."""
from __future__ import annotations

from PySide6.QtWidgets import QMessageBox

STEPS = (
    ("Open your scene", "File &gt; Open Scene... (or drop the file on the window). A glTF from Blender keeps "
     "its cameras and sun (the toolbar's Camera list); OBJ, PLY and STL work too. A model from CAD, or an STL "
     "or PLY whose ground is its xy plane, stands on its side: set the dialog's Up axis to Z up."),
    ("Start from a preset", "File &gt; New from Preset... and pick a fog: it is fitted to your scene's size. "
     "Design &gt; Fit to Scene moves and rescales a design made for another scene until its fog fills "
     "yours (a design that already fits is left alone)."),
    ("Shape it", "Select a term in Terms and change it in the Inspector; Add puts in more terms; Fog settings "
     "holds the colour, distances and wind. Hover over a control for its meaning and unit; Ctrl+Z undoes."),
    ("Check it", "Orbit with a left drag, fly with Tab; the View menu switches between the final image, the "
     "transmittance, the optical depth and a density slice."),
    ("Save and export", "File &gt; Save writes the design (.json, which <tt>fogdesign render</tt> and "
     "<tt>fogdesign validate</tt> read); the File menu's Export entries write what other tools take "
     "(the viewport image, the shader and volume exports)."),
)
"""(title, what to do) of each step, rich text."""


def quick_start_html() -> str:
    items = "".join(f"<li><b>{title}</b>: {text}</li>" for title, text in STEPS)
    return f"<p>From an empty design to an exported fog in five steps:</p><ol>{items}</ol>"


def show_quick_start(parent) -> None:
    box = QMessageBox(QMessageBox.Information, "Quick start", quick_start_html(), QMessageBox.Ok, parent)
    box.setObjectName("quick-start")
    box.exec()
