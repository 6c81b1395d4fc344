"""The list of terms: add (by type), remove, duplicate, reorder, enable (check box), rename (edit)."""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QHBoxLayout, QListWidget, QListWidgetItem, QMenu, QToolButton

from fogcore.families import FAMILIES

from .document import term_label
from .family_extras import add_help
from .fields import DocumentPanel
from .term_defaults import new_term


class TermListPanel(DocumentPanel):
    """The design's terms (it redraws when the design's ``terms`` change); new terms fit the view's scene."""

    def __init__(self, document, view, parent=None):
        super().__init__(document, parent)
        self.view = view
        layout = self.box
        self.list = QListWidget()
        self.list.setToolTip("The terms summed into the fog: select one to edit it in the Inspector; tick to "
                             "enable, double-click (or F2) to rename, Delete removes it; the Up and Down "
                             "buttons reorder")
        self.list.setEditTriggers(QListWidget.DoubleClicked | QListWidget.EditKeyPressed)
        self.list.currentRowChanged.connect(self._on_row_change)
        self.list.itemChanged.connect(self._on_item_change)
        self.list.setMinimumHeight(120)
        # Edit > Remove Term: the menu shows its key, Delete, which acts in the list alone (in a text box
        # it deletes a character, on the timeline's key strip it removes the selected key)
        self.remove_action = QAction("Re&move Term", self.list)
        self.remove_action.setShortcut(QKeySequence.Delete)
        self.remove_action.setShortcutContext(Qt.WidgetShortcut)
        self.remove_action.setStatusTip("Remove the selected term (one undo step)")
        self.remove_action.triggered.connect(self._remove)
        self.list.addAction(self.remove_action)
        layout.addWidget(self.list, 1)

        buttons = QHBoxLayout()
        self.add_button = QToolButton()
        self.add_button.setToolTip("Add a term: pick its family (constant, cosine, polynomial, point, line, "
                                   "sphere, height, gaussian); it is sized to the scene")
        self.add_button.setText("Add")
        self.add_button.setPopupMode(QToolButton.InstantPopup)
        menu = QMenu(self.add_button)
        self.add_actions = {}
        for kind in FAMILIES:
            action = QAction(f"{kind} - {add_help(kind)}", menu)
            action.triggered.connect(lambda _=False, k=kind: self.add(k))
            menu.addAction(action)
            self.add_actions[kind] = action
        self.add_button.setMenu(menu)
        buttons.addWidget(self.add_button)
        self.remove_button = self._button("Remove", "Delete the selected term", self._remove)
        self.duplicate_button = self._button("Duplicate", "Copy the selected term", self._duplicate)
        self.up_button = self._button("Up", "Move the selected term up", lambda: self._move(-1))
        self.down_button = self._button("Down", "Move the selected term down", lambda: self._move(1))
        for b in (self.remove_button, self.duplicate_button, self.up_button, self.down_button):
            buttons.addWidget(b)
        buttons.addStretch(1)
        layout.addLayout(buttons)

        document.fields_changed.connect(self._on_fields_change)
        document.selection_changed.connect(self._on_selection_change)
        self._on_design_change(document.design)

    def _button(self, text, tip, slot):
        b = QToolButton()
        b.setText(text)
        b.setToolTip(tip)
        b.clicked.connect(slot)
        return b

    # --- model -> widgets ------------------------------------------------------

    def _on_fields_change(self, names) -> None:
        if "terms" in names:
            self._on_design_change(self.document.design)

    def _on_design_change(self, design) -> None:
        self.list.blockSignals(True)
        while self.list.count() > len(design.terms):
            self.list.takeItem(self.list.count() - 1)
        for i, term in enumerate(design.terms):
            item = self.list.item(i)
            if item is None:
                item = QListWidgetItem()
                item.setFlags(item.flags() | Qt.ItemIsEditable | Qt.ItemIsUserCheckable)
                self.list.addItem(item)
            label = term_label(term, i)
            if item.text() != label:
                item.setText(label)
            item.setToolTip(f"{term.type}: {add_help(term.type)}; double-click to rename, "
                            "tick to enable")
            item.setCheckState(Qt.Checked if term.enabled else Qt.Unchecked)
            item.setForeground(Qt.black if term.enabled else Qt.gray)
        self.list.setCurrentRow(self.document.selected)
        self.list.blockSignals(False)
        self._update_buttons()

    def _on_selection_change(self, index: int) -> None:
        self.list.blockSignals(True)
        self.list.setCurrentRow(index)
        self.list.blockSignals(False)
        self._update_buttons()

    def _update_buttons(self) -> None:
        i, n = self.document.selected, len(self.document.design.terms)
        for b in (self.remove_button, self.duplicate_button, self.remove_action):
            b.setEnabled(i >= 0)
        self.up_button.setEnabled(i > 0)
        self.down_button.setEnabled(0 <= i < n - 1)

    # --- widgets -> model ------------------------------------------------------

    def _on_row_change(self, row: int) -> None:
        self.document.select(row)

    def _on_item_change(self, item) -> None:
        i = self.list.row(item)
        term = self.document.design.terms[i]
        enabled = item.checkState() == Qt.Checked
        if enabled != term.enabled:
            self.document.edit_term(i, ("Enable " if enabled else "Disable ") + term_label(term, i), enabled=enabled)
            return
        text = item.text().strip()
        if text != term_label(term, i):
            self.document.edit_term(i, f"Rename {term_label(term, i)}", name=text or None)
        elif item.text() != text:   # "haze " typed over "haze": no rename, and the row shows the name again
            self.list.blockSignals(True)
            item.setText(text)
            self.list.blockSignals(False)

    def add(self, kind: str) -> None:
        index = self.document.selected + 1 if self.document.selected >= 0 else None
        self.document.add_term(new_term(kind, self.view.scene, self.document.design, self.view.t), index)

    def _remove(self) -> None:
        if self.document.selected >= 0:
            self.document.remove_term(self.document.selected)

    def _duplicate(self) -> None:
        if self.document.selected >= 0:
            self.document.duplicate_term(self.document.selected)

    def _move(self, step: int) -> None:
        i = self.document.selected
        if i >= 0:
            self.document.move_term(i, i + step)
