"""Cut, copy and paste of terms through the system clipboard (the Edit menu, Ctrl+X / C / V).

A term travels as the JSON a design file holds it in (:func:`fogcore.io.terms_dumps`), as plain text
and under :data:`MIME`, so it goes from one design to another, between editor windows or processes,
into a text editor and back; pasted text is read by :func:`fogcore.io.terms_loads` (a term, a list
of terms or a whole design) and checked as a design file's terms are. A paste inserts after the
selected term as one undo step. A term's animation tracks stay with its design (its values at rest
are copied, and the status line says so).

The keys are the window's, except where a text box has the focus: its own text is cut, copied and
pasted there, as everywhere.
"""
from __future__ import annotations

from PySide6.QtCore import QMimeData
from PySide6.QtGui import QGuiApplication

import fogcore
from fogcore import io

MIME = "application/x-fogdesign-terms+json"


def copy_selected(document, cut: bool = False) -> str:
    """Put the selected term on the clipboard (and remove it with ``cut``); the status text."""
    index, term = document.selected, document.selected_term
    if term is None:
        return "Select a term to copy it"
    text = io.terms_dumps([term])
    data = QMimeData()
    data.setText(text)
    data.setData(MIME, text.encode("utf-8"))
    QGuiApplication.clipboard().setMimeData(data)
    name = (term.name or term.type) + _at_rest(_tracks(document.design, f"/terms/{index}/"), "its", "not copied")
    if cut:
        document.remove_term(index)
        return f"Cut {name}"
    return f"Copied {name}"


def paste(document) -> str:
    """Insert the clipboard's terms after the selected term (one undo step); the status text.
    Raises :class:`fogcore.DesignError` (one line naming the clipboard and the place) for text that
    is not fog terms."""
    data = QGuiApplication.clipboard().mimeData()
    if data is not None and data.hasFormat(MIME):
        text = bytes(data.data(MIME)).decode("utf-8", errors="replace")
    else:
        text = QGuiApplication.clipboard().text()
    if not text.strip():
        raise fogcore.DesignError("the clipboard: it holds no text; copy a term (Ctrl+C) or its JSON first")
    terms, design = io.terms_loads(text, "the clipboard")
    at = document.selected + 1 if document.selected_term is not None else len(document.design.terms)
    if len(document.design.terms) + len(terms) > io.MAX_TERMS:
        raise fogcore.DesignError(f"the clipboard: {len(terms)} more terms would make "
                                  f"{len(document.design.terms) + len(terms)}; a design holds at most {io.MAX_TERMS}")
    document.add_terms(terms, at, f"Paste {len(terms)} term{'s' if len(terms) > 1 else ''}")
    return (f"Pasted {len(terms)} term{'s' if len(terms) > 1 else ''}"
            + _at_rest(_tracks(design, "/terms/"), "the", "of the design copied not taken"))


def _tracks(design, prefix: str) -> int:
    """How many of ``design``'s animation tracks key a field under the pointer ``prefix``."""
    animation = design.animation if design is not None else None
    return sum(track.target.startswith(prefix) for track in animation.tracks) if animation else 0


def _at_rest(tracks: int, whose: str, where: str) -> str:
    """The status line's note that ``tracks`` animation tracks did not travel with the terms."""
    return f" at rest ({whose} {tracks} track{'s' if tracks > 1 else ''} {where})" if tracks else ""

