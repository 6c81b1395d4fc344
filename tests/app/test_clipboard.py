"""Cut, copy and paste of terms (Edit menu, Ctrl+X / C / V) through the system clipboard."""
from __future__ import annotations

import json

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication

import fogcore
from fogcore import io

from app.term_clipboard import MIME
from call_counts import counted


@pytest.fixture
def other_window(qtbot):
    """A second editor window on figure 7 (another design to paste into)."""
    from pathlib import Path

    from app.mainwindow import MainWindow

    w = MainWindow()
    qtbot.addWidget(w)
    w.open_design(Path(__file__).resolve().parents[2] / "scenes" / "fig7-polynomials.json")
    yield w
    w.document.undo_stack.setClean()


def test_a_copied_term_pastes_into_another_design_equal_and_undoes_whole(window, other_window):
    source = window.document
    source.select(3)                                   # the sample's polynomial
    term = source.selected_term
    window.copy_action.trigger()
    clip = QApplication.clipboard()
    assert json.loads(clip.text()) == io.to_dict(source.design)["terms"][3]       # the file's own JSON
    assert bytes(clip.mimeData().data(MIME)).decode() == clip.text()
    assert window.statusBar().currentMessage().startswith("Copied")

    target = other_window.document
    before = fogcore.dumps(target.design)
    target.select(0)
    other_window.paste_action.trigger()
    assert target.design.terms[1] == term and len(target.design.terms) == 3
    assert target.selected == 1 and other_window.statusBar().currentMessage() == "Pasted 1 term"
    target.undo_stack.undo()                           # one step
    assert fogcore.dumps(target.design) == before


def test_cut_removes_the_term_and_paste_puts_it_back_after_the_selection(window):
    doc = window.document
    original = doc.design
    doc.select(1)
    term = doc.selected_term
    window.cut_action.trigger()
    assert term not in doc.design.terms and len(doc.design.terms) == len(original.terms) - 1
    doc.select(0)
    window.paste_action.trigger()                      # after term 0: where it was
    assert doc.design.terms == original.terms
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert fogcore.dumps(doc.design) == fogcore.dumps(original)


def test_pasting_json_text_from_elsewhere(window):
    doc = window.document
    QApplication.clipboard().setText('[{"type": "constant", "weight": 0.002},\n'
                                     ' {"type": "gaussian", "weight": 0.5, "center": [1, 2, 3], "sigma": 4}]')
    doc.select(len(doc.design.terms) - 1)
    n = len(doc.design.terms)
    window.paste_action.trigger()
    assert [t.type for t in doc.design.terms[n:]] == ["constant", "gaussian"]
    assert doc.design.terms[n + 1].center == (1.0, 2.0, 3.0)
    assert window.statusBar().currentMessage() == "Pasted 2 terms"


@pytest.mark.parametrize("text, says", [
    ("hello", "the clipboard: line 1 column 1: not JSON"),
    ('{"type": "cosine", "weight": 1, "direction": [1, 0, 0], "wavelength": 0}', "the clipboard: /wavelength"),
    ("", "the clipboard: it holds no text"),
])
def test_a_paste_of_what_is_not_a_term_says_why_in_one_line_and_changes_nothing(window, text, says):
    doc = window.document
    before, steps = fogcore.dumps(doc.design), doc.undo_stack.count()
    QApplication.clipboard().setText(text)
    window.paste_action.trigger()
    message = window.statusBar().currentMessage()
    assert message.startswith(says) and "\n" not in message
    assert fogcore.dumps(doc.design) == before and doc.undo_stack.count() == steps


def test_ctrl_c_copies_a_text_box_own_text_and_the_term_list_copies_the_term(qtbot, window, show_active):
    show_active(window, (1600, 900))
    doc = window.document
    doc.select(2)
    name = window.global_panel.name                    # a text box: its own text, as everywhere
    name.setFocus()
    name.selectAll()
    qtbot.keyClick(name, Qt.Key_C, Qt.ControlModifier)
    assert QApplication.clipboard().text() == name.text() != ""
    terms = window.term_list.list                      # the list: the selected term (not its row's label)
    terms.setFocus()
    qtbot.keyClick(terms, Qt.Key_C, Qt.ControlModifier)
    assert io.terms_loads(QApplication.clipboard().text()).terms == [doc.design.terms[2]]
    n = len(doc.design.terms)
    qtbot.keyClick(terms, Qt.Key_V, Qt.ControlModifier)
    assert len(doc.design.terms) == n + 1 and doc.design.terms[3] == doc.design.terms[2]


def test_cut_and_copy_are_greyed_out_with_no_term_selected(window):
    """As in any editor, the menu says what a click would do: with no term selected there is nothing
    to cut or copy (the keys then reach nothing either), and paste stays on."""
    doc = window.document
    doc.select(1)
    assert window.cut_action.isEnabled() and window.copy_action.isEnabled()
    doc.select(-1)
    assert not window.cut_action.isEnabled() and not window.copy_action.isEnabled()
    assert window.paste_action.isEnabled()
    doc.select(len(doc.design.terms) - 1)
    while doc.design.terms:                            # cutting the last term leaves nothing selected
        window.cut_action.trigger()
    assert doc.selected == -1 and not window.copy_action.isEnabled()
    doc.undo_stack.undo()                              # the term comes back, selected
    assert doc.selected_term is not None and window.copy_action.isEnabled()


def test_copying_or_pasting_animated_terms_says_their_tracks_stay_behind(window):
    """A term's tracks stay with its design: the status line says so, else an animated term pasted
    still looked like a success in full (figure 10's rolling wall came out static)."""
    from pathlib import Path

    doc = window.document
    fig10 = Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json"
    window.open_design(fig10)
    doc.select(4)                                      # the polynomial wall, its control keyed
    window.copy_action.trigger()
    assert window.statusBar().currentMessage() == "Copied rolling wall at rest (its 1 track not copied)"
    window.cut_action.trigger()                        # cut: the track goes with the term, not onto the clipboard
    assert window.statusBar().currentMessage() == "Cut rolling wall at rest (its 1 track not copied)"
    doc.undo_stack.undo()
    doc.select(0)                                      # the constant: not animated
    window.copy_action.trigger()
    assert window.statusBar().currentMessage() == "Copied base"
    QApplication.clipboard().setText(fig10.read_text())
    window.paste_action.trigger()
    assert window.statusBar().currentMessage() == "Pasted 6 terms at rest (the 2 tracks of the design copied not taken)"


def test_a_pasted_design_is_parsed_and_checked_once(window, monkeypatch):
    """A paste read the clipboard as terms, then again as a design to count its tracks: figure 10's
    text was parsed and checked twice (and a 20 MB design took twice as long to paste)."""
    from pathlib import Path

    from fogcore import json_strict

    calls = {"parse": 0, "from_dict": 0}
    monkeypatch.setattr(json_strict, "parse", counted(calls, "parse", json_strict.parse))
    monkeypatch.setattr(io, "from_dict", counted(calls, "from_dict", io.from_dict))
    text = (Path(__file__).resolve().parents[2] / "scenes" / "fig10-bridge-wind.json").read_text()
    io.loads(text)                                     # one read of the file: the measure
    once = dict(calls)
    QApplication.clipboard().setText(text)
    window.paste_action.trigger()
    assert window.statusBar().currentMessage() == "Pasted 6 terms at rest (the 2 tracks of the design copied not taken)"
    assert once["parse"] == 1 and calls == {name: 2 * n for name, n in once.items()}
