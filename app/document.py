"""The editor's document: the current FogDesign, its file, its undo stack.

Widgets never modify a design themselves: they call :meth:`Document.apply` (or one
of the helpers built on it), which pushes a :class:`DesignCommand` on the undo
stack. Designs are frozen, so a command keeps the design before and after and
undo is exact: undoing back to the start gives back the very object loaded
from the file (``fogcore.dumps`` of it equals the file's canonical text).

Continuous edits (a slider drag, a point drag in the viewport) pass a
``merge`` key: successive commands with the same key merge into one undo step
until :meth:`Document.end_merge` is called (on slider release). While such an
edit is open :attr:`Document.merging` is True (the viewport previews at reduced
quality then) and ``end_merge`` emits ``edit_finished``.
"""
from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoCommand, QUndoStack

import fogcore
from fogcore import FogDesign
from fogcore.animation import pointer_tokens
from fogcore.retarget import follow_terms
from fogcore.terms import Term

from .literal_text import menu_text


class DesignCommand(QUndoCommand):
    """Replace the document's design (and selection); undo puts the old one back."""

    MERGE_ID = 0x464F47  # "FOG"

    def __init__(self, document: "Document", before: FogDesign, after: FogDesign, text: str,
                 merge=None, selection_before: int = -1, selection_after: int = -1):
        # the text before the first line break is the command's (the history's), the one after it the
        # Undo / Redo menu items' (QUndoCommand.actionText), where an '&' would underline the next letter;
        # a line break of the text's own (a term named on two lines) is a space in both
        text = " ".join(text.splitlines())
        super().__init__(f"{text}\n{menu_text(text)}")
        self.document = document
        self.before, self.after = before, after
        self.merge = merge
        self.selection_before, self.selection_after = selection_before, selection_after

    def id(self) -> int:  # noqa: A003 - Qt's name
        return self.MERGE_ID if self.merge is not None else -1

    def mergeWith(self, other) -> bool:  # noqa: N802 - Qt's name
        if not isinstance(other, DesignCommand) or other.merge is None or other.merge != self.merge:
            return False
        self.after = other.after
        self.selection_after = other.selection_after
        if self.after == self.before:
            # back where it started (a drag cancelled with Esc, or a slider taken back): no undo step
            # is left, and the design is unmodified again if it was saved there
            self.setObsolete(True)
        return True

    def redo(self) -> None:
        self.document._set(self.after, self.selection_after)

    def undo(self) -> None:
        self.document._set(self.before, self.selection_before)


class Document(QObject):
    """The current design, its path and clean state, the undo stack and the selection.

    (How it is looked at, the render settings, camera, time and scene, is :class:`app.view_state.ViewState`.)

    Signals
    -------
    changed(FogDesign)       the design changed (any edit, undo, redo, open)
    fields_changed(frozenset) the names of the design's top-level fields that changed with it
                             ("terms", "fog_color", ...): panels redraw only for the fields they show
    selection_changed(int)   the selected term index (-1: none)
    path_changed(str)        the file path ('' for an unsaved design)
    modified_changed(bool)   the design differs from the saved file
    edit_finished()          a continuous edit (slider drag, gizmo drag) ended
    notice(str)              one line on an edit a panel refused (a zero direction, a sphere's
                             half-density radius inside its core): the window's status bar shows it
    replaced()               another design took the document's place (open, new, recovery), before
                             its changed(): what was under way on the old one (Place mode) ends
    """

    changed = Signal(object)
    fields_changed = Signal(object)
    selection_changed = Signal(int)
    path_changed = Signal(str)
    modified_changed = Signal(bool)
    edit_finished = Signal()
    notice = Signal(str)
    replaced = Signal()

    def __init__(self, design: FogDesign | None = None, path: str | None = None, parent=None):
        super().__init__(parent)
        self.undo_stack = QUndoStack(self)
        self.undo_stack.cleanChanged.connect(self._on_clean_changed)
        self._design = design if design is not None else FogDesign()
        self._path = str(path) if path else ""
        self._on_disk = file_digest(self._path)
        self._selected = 0 if self._design.terms else -1
        self._merge_session = 0
        self._merge_open = False
        # edit_filter(before, after, merge key or None) -> the design to apply instead (app.keying: an edit
        # of an animated field becomes a key at the current time); None: edits apply as they are
        self.edit_filter = None

    def _on_clean_changed(self, clean: bool) -> None:
        try:
            self.modified_changed.emit(not clean)
        except RuntimeError:  # the document is being destroyed
            pass

    # --- state ---------------------------------------------------------------

    @property
    def design(self) -> FogDesign:
        return self._design

    @property
    def path(self) -> str:
        return self._path

    @property
    def selected(self) -> int:
        return self._selected

    @property
    def selected_term(self) -> Term | None:
        if 0 <= self._selected < len(self._design.terms):
            return self._design.terms[self._selected]
        return None

    @property
    def merging(self) -> bool:
        """True while a continuous edit (merged into one undo step) is in progress."""
        return self._merge_open

    def is_modified(self) -> bool:
        return not self.undo_stack.isClean()

    def display_name(self) -> str:
        return Path(self._path).name if self._path else "untitled"

    def select(self, index: int) -> None:
        index = index if 0 <= index < len(self._design.terms) else -1
        if index != self._selected:
            self._selected = index
            self.selection_changed.emit(index)

    def _set(self, design: FogDesign, selection: int) -> None:
        """Called by commands only."""
        before, self._design = self._design, design
        self._emit_changed(changed_fields(before, design))
        if selection < -1 or selection >= len(design.terms):
            selection = len(design.terms) - 1
        if selection != self._selected:
            self._selected = selection
            self.selection_changed.emit(selection)

    def _emit_changed(self, fields: frozenset) -> None:
        self.changed.emit(self._design)
        self.fields_changed.emit(fields)

    # --- edits (all through the undo stack) ------------------------------------

    def apply(self, design: FogDesign, text: str, merge=None, select: int | None = None) -> None:
        """Push a command that makes ``design`` current; ``merge``: a key for continuous edits.
        An edit the edit filter refuses pushes nothing and re-emits the fields it would have changed."""
        if merge is None:
            self._merge_open = False
        key = None if merge is None else (merge, self._merge_session)
        if self.edit_filter is not None:
            asked, design = design, self.edit_filter(self._design, design, key)
            if design == self._design and asked != design:
                # refused (a key declined): the widget that made the edit shows the refused value;
                # the panels showing those fields redraw from the unchanged design
                self._emit_changed(changed_fields(self._design, asked))
        if design == self._design and select in (None, self._selected):
            return
        if merge is None:
            self._merge_session += 1
        else:
            self._merge_open = True
        after_sel = self._selected if select is None else select
        self.undo_stack.push(DesignCommand(self, self._design, design, text, key, self._selected, after_sel))

    def end_merge(self) -> None:
        """End a continuous edit: the next edit starts a new undo step."""
        self._merge_session += 1
        if self._merge_open:
            self._merge_open = False
            self.edit_finished.emit()

    def cancel_edit(self, design: FogDesign, text: str, merge) -> None:
        """End the continuous edit ``merge`` by going back to ``design`` (where it started, Esc):
        the merged undo step is dropped when nothing is left changed."""
        self.apply(design, text, merge)
        self.end_merge()

    def set_fields(self, text: str, merge=None, **fields) -> None:
        """Change top-level design fields (fog_color=..., max_distance=...)."""
        self.apply(dataclasses.replace(self._design, **fields), text, merge)

    def replace_term(self, index: int, term: Term, text: str, merge=None) -> None:
        terms = list(self._design.terms)
        terms[index] = term
        self.apply(dataclasses.replace(self._design, terms=tuple(terms)), text, merge)

    def edit_term(self, index: int, text: str | None = None, merge=None, **fields) -> None:
        """Change fields of term ``index`` (weight=..., center=...)."""
        term = self._design.terms[index]
        text = text or f"Change {', '.join(fields)} of {term_label(term, index)}"
        self.replace_term(index, dataclasses.replace(term, **fields), text, merge)

    def add_terms(self, new_terms, index: int | None = None, text: str | None = None) -> None:
        terms = list(self._design.terms)
        index = len(terms) if index is None else index
        origin = list(range(len(terms)))
        terms[index:index] = list(new_terms)
        origin[index:index] = [None] * len(new_terms)
        text = text or f"Add {', '.join(t.type for t in new_terms)}"
        self._apply_terms(terms, origin, text, select=index)

    def add_term(self, term: Term, index: int | None = None) -> None:
        self.add_terms([term], index, f"Add {term.type}")

    def remove_term(self, index: int) -> None:
        terms = list(self._design.terms)
        removed = terms.pop(index)
        origin = [i for i in range(len(self._design.terms)) if i != index]
        self._apply_terms(terms, origin, f"Remove {term_label(removed, index)}", select=min(index, len(terms) - 1))

    def duplicate_term(self, index: int) -> None:
        term = self._design.terms[index]
        copy = dataclasses.replace(term, name=(term.name + " copy") if term.name else None)
        terms = list(self._design.terms)
        terms.insert(index + 1, copy)
        origin = list(range(len(self._design.terms)))
        origin.insert(index + 1, index)                 # the copy keeps the original's tracks
        self._apply_terms(terms, origin, f"Duplicate {term_label(term, index)}", select=index + 1)

    def move_term(self, index: int, to: int) -> None:
        terms = list(self._design.terms)
        if not (0 <= to < len(terms)) or to == index:
            return
        term = terms.pop(index)
        terms.insert(to, term)
        origin = list(range(len(terms)))
        origin.insert(to, origin.pop(index))
        self._apply_terms(terms, origin, f"Move {term_label(term, index)}", select=to)

    def _apply_terms(self, terms, origin, text: str, select: int) -> None:
        """New terms (``origin[i]``: the old index of new term i, None if new), the tracks following them."""
        self.apply(follow_terms(self._design, terms, origin), text, select=select)

    # --- files -----------------------------------------------------------------

    def load_file(self, path) -> None:
        """Open a design file; raises fogcore.DesignError (and changes nothing) if it is bad."""
        design = fogcore.load(path)
        self.reset(design, str(Path(path).resolve()))

    def reset(self, design: FogDesign, path: str = "") -> None:
        """Start over with ``design`` (open, new, recovery), the file ``path`` as it is now on disk
        (:meth:`changed_on_disk`): empties the undo stack."""
        self.undo_stack.clear()
        self._merge_session += 1
        self._merge_open = False
        self._design = design
        self._selected = 0 if design.terms else -1
        self._path = path
        self._on_disk = file_digest(path)
        self.replaced.emit()
        self._emit_changed(frozenset(f.name for f in dataclasses.fields(design)))
        self.selection_changed.emit(self._selected)
        self.path_changed.emit(path)
        self.modified_changed.emit(self.is_modified())

    def save(self, path=None) -> None:
        """Write the design (atomically); raises OSError, or DesignError for a design the loader would
        refuse, leaving the file and the state as they were."""
        path = str(Path(path or self._path).resolve())
        fogcore.save(self._design, path)
        self._on_disk = file_digest(path)
        if path != self._path:
            self._path = path
            self.path_changed.emit(path)
        self.undo_stack.setClean()

    def changed_on_disk(self) -> bool:
        """Whether the design's file now holds other bytes than when it was opened or last saved here
        (another program or editor wrote it); a file since removed is not (saving writes it again)."""
        now = file_digest(self._path)
        return now is not None and now != self._on_disk

    def revert(self) -> None:
        """Re-read the file from disk (raises DesignError if it became bad)."""
        if self._path:
            selected = self._selected
            self.load_file(self._path)
            self.select(selected)


def file_digest(path) -> str | None:
    """The SHA-256 of the file ``path``'s bytes; None for no path or a file that cannot be read."""
    if not path:
        return None
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def changed_fields(before: FogDesign, after: FogDesign) -> frozenset:
    """The names of the top-level fields whose values differ between two designs."""
    return frozenset(f.name for f in dataclasses.fields(after) if getattr(before, f.name) != getattr(after, f.name))


def term_label(term: Term, index: int | None = None) -> str:
    """What the term list shows: its name, or its type and number."""
    if term.name:
        return term.name
    return f"{term.type} {index + 1}" if index is not None else term.type


FOG_SETTING_LABELS = {
    "/fog_color": "fog colour", "/max_distance": "max distance", "/sky_distance": "sky distance",
    "/start_distance": "start distance", "/max_opacity": "max opacity",
    "/inscattering/color": "in-scattering colour", "/inscattering/strength": "in-scattering strength",
    "/inscattering/exponent": "in-scattering exponent"}
"""The Fog settings' animatable fields in the words their panel shows (its rows, its group's title):
the key strip's rows, Make loop's lines and the panel's undo steps name them so."""


def track_label(design, target: str) -> str:
    """``rolling wall control`` for /terms/4/control (the term's label and its field), ``fog colour`` for
    /fog_color (:data:`FOG_SETTING_LABELS`); any other pointer as it is, without its first slash."""
    tokens = pointer_tokens(target)
    if len(tokens) >= 3 and tokens[0] == "terms" and int(tokens[1]) < len(design.terms):
        i = int(tokens[1])
        return f"{term_label(design.terms[i], i)} {'/'.join(tokens[2:])}"
    return FOG_SETTING_LABELS.get(target, target.lstrip("/"))
