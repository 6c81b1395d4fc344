"""Keyed values in the panels: key buttons beside numeric fields, animated values shown, edits made keys.

* :func:`key_edit` is the document's edit filter (:attr:`Document.edit_filter`): an edit that
  changes the plain value of a field that has a track (a slider on a keyed weight) becomes a key
  at the current time instead, changing the key there or adding one (auto-key on; off: it asks
  once per edit or drag), since the track, not the plain value, decides what is shown.
* :class:`KeyButtons`: a small key button at the end of each registered field's row (weights,
  wind factors, positions, shape values, a polynomial's control values as one array, fog settings, their
  colours included): "◆" checked when the field has a key at
  the current time, "◇" when it has a track but no key there, "+" when it is not animated;
  clicking adds a key there with the value shown, or removes that key. A keyed field shows its
  animated value at the current time, marked by the button, and the inspector shows an animated
  term as it is at that time (a polynomial's curve too). An edit that changes the shape of a
  keyed value (a polynomial's degree) drops that value's track: its keys no longer fit; so does
  an edit that turns the keyed field off (the sky distance, in-scattering, a line's length).
  In a looping animation "the current time" of a key is the time the tracks read, t modulo the
  duration (the end, t = duration, is the key at 0 s), since that key is the one shown; removing
  the key at 0 s removes the track's key at the duration too (one moment, as setting it).
Every change goes through the document (one undo step each). While the timeline plays, the
buttons and the animated term follow the time every :data:`PLAYING_FOLLOW_MS` (redrawing the
inspector on every frame cost a third of the frame rate), and exactly when it pauses.
"""
from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QMessageBox, QToolButton, QWidget

import fogcore
from fogcore.animation import assign, resolve
from fogcore.keyframes import key_at, remove_key_at, set_key, track_index, track_key_time, zero_direction

from .document import track_label
from .key_marks import key_mark

PLAYING_FOLLOW_MS = 100
"""While playing, the key buttons and the inspector show the time at most this often (ms)."""


def _plain(design):
    return fogcore.to_dict(design, complete=True)


def animated_value(design, target: str, t: float):
    """The value ``target`` shows at time ``t`` (the track's, or the plain value)."""
    return resolve(_plain(design.at(t)), target)


class KeyFilter:
    """The document's edit filter: plain-value edits of animated fields become keys at ``view.t`` (in a
    looping animation at the time the tracks read then, :func:`~fogcore.keyframes.track_key_time`)."""

    def __init__(self, view, auto_key=None, parent=None, notice=None):
        self.view, self.auto_key, self.parent = view, auto_key, parent
        self.notice = notice       # notice(text): says why an edit was refused (the status line)
        self._answer = None        # (merge session, yes/no) of the last question

    def __call__(self, before, after, session):
        result = self._keyed(before, after, session)
        found = zero_direction(result) if result is not before else None
        if found is not None and zero_direction(before) is None:
            target, t0, t1 = found     # (keys opposite at 0 and 10 s: no direction at 5 s, nothing drawn)
            if self.notice is not None:
                self.notice(f"Refused: {track_label(before, target)}'s keys at {t0:g} s and {t1:g} s would point "
                            "opposite ways, so between them it would pass through no direction; turn one a little")
            return before
        return result

    def _keyed(self, before, after, session):
        """``after`` with plain-value edits of animated fields made keys (or ``before``: a key declined)."""
        animation = before.animation
        if animation is None or not animation.tracks or after.animation != animation \
                or len(after.terms) != len(before.terms):
            return after
        was, now = _plain(before), _plain(after)
        gone = [tr.target for tr in animation.tracks if not _holds_number(now, tr.target)]
        changed = [tr.target for tr in animation.tracks if tr.target not in gone and _differs(was, now, tr.target)]
        if not changed and not gone:
            return after
        t = track_key_time(before, self.view.t)
        result = after
        for target in gone:        # its field turned off (the sky distance, in-scattering): no value to key
            result = _without_track(result, target)
        for target in changed:
            value = resolve(now, target)
            if np.shape(value) != np.shape(resolve(was, target)):
                result = _without_track(result, target)    # a new degree: the keys cannot follow
                continue
            if key_at(before, target, t) is None and not self._may_add(session, track_label(before, target), t):
                return before
            restored = fogcore.from_dict(_assign(_plain(result), target, resolve(was, target)))
            result = set_key(restored, target, t, value)
        return result

    def _may_add(self, session, label, t) -> bool:
        """``label``: the track's row on the timeline (``river mist weight``), not its JSON Pointer."""
        if self.auto_key is None or self.auto_key.isChecked():
            return True
        if session is not None and self._answer is not None and self._answer[0] == session:
            return self._answer[1]
        answer = QMessageBox.question(self.parent, "Add a key?", f"{label} has no key at {t:g} s. Add one?",
                                      QMessageBox.Yes | QMessageBox.No, QMessageBox.Yes) == QMessageBox.Yes
        self._answer = (session, answer)
        return answer


def _without_track(design, target):
    from dataclasses import replace

    tracks = tuple(tr for tr in design.animation.tracks if tr.target != target)
    return replace(design, animation=replace(design.animation, tracks=tracks))


def _holds_number(document, target) -> bool:
    """``target`` names a value in ``document`` (a plain dict), not null: what a track can key."""
    try:
        return resolve(document, target) is not None
    except (KeyError, TypeError, ValueError, IndexError):
        return False


def _differs(a, b, target) -> bool:
    try:
        return not np.array_equal(np.asarray(resolve(a, target), dtype=float), np.asarray(resolve(b, target), float))
    except (KeyError, TypeError, ValueError):
        return False


def _assign(document, target, value):
    assign(document, target, value)
    return document


class KeyButtons:
    """Key buttons for fields: ``add(field, target)`` with ``target()`` giving the field's JSON Pointer
    (or None when nothing is shown); a field with ``set_value`` shows the animated value itself, unless
    it shows a part of it (``whole=False``: a polynomial's half width of the axis picked, of a list).
    ``player`` (app.timeline.Player, optional): while it plays they follow every PLAYING_FOLLOW_MS."""

    def __init__(self, document, view, inspector=None, player=None):
        self.document, self.view, self.inspector, self.player = document, view, inspector, player
        self.entries = []           # (field, target function, button, whole: the field shows the whole value)
        self._follow = QTimer()     # while playing: one refresh per PLAYING_FOLLOW_MS
        self._follow.setSingleShot(True)
        self._follow.setInterval(PLAYING_FOLLOW_MS)
        self._follow.timeout.connect(self.refresh)
        document.fields_changed.connect(lambda _names: self.refresh())   # after the panels' own refresh
        document.selection_changed.connect(lambda _i: self.refresh())
        view.time_changed.connect(lambda _t: self._on_time())
        if player is not None:
            player.playing_changed.connect(lambda playing: playing or self._on_pause())

    def _on_time(self) -> None:
        if self.player is not None and self.player.playing:
            if not self._follow.isActive():
                self._follow.start()
        else:
            self.refresh()

    def _on_pause(self) -> None:
        self._follow.stop()
        self.refresh()

    def add(self, field, target, whole: bool = True) -> QToolButton:
        button = QToolButton()
        button.setAutoRaise(True)
        button.setCheckable(True)
        button.setFixedWidth(22)
        button.clicked.connect(lambda _=False: self.toggle(target()))
        last = _last_tab_stop(field)
        field.layout().addWidget(button)
        if last is not None:         # Tab: the field's box, then its key button (they came after every panel)
            QWidget.setTabOrder(last, button)
        self.entries.append((field, target, button, whole))
        self._show(field, target, button, whole)
        return button

    def toggle(self, target) -> None:
        if target is None:
            return
        design = self.document.design
        t = track_key_time(design, self.view.t)
        label = track_label(design, target)      # the strip's row (long banks weight), not /terms/1/weight
        if key_at(design, target, t) is not None:
            self.document.apply(remove_key_at(design, target, t), f"Remove key of {label} at {t:g} s")
        else:
            self.document.apply(set_key(design, target, t, animated_value(design, target, t)),
                                f"Key {label} at {t:g} s")

    def refresh(self) -> None:
        for entry in self.entries:
            self._show(*entry)
        self._show_animated_term()

    def _show_animated_term(self) -> None:
        """The inspector shows the selected term as it is at the current time when it has tracks."""
        design, i = self.document.design, self.document.selected
        if self.inspector is None or i < 0 or design.animation is None or not any(
                tr.target.startswith(f"/terms/{i}/") for tr in design.animation.tracks):
            return
        term = design.at(self.view.t).terms[i]
        self.inspector.common.show_term(i, term, reset_range=False)
        self.inspector.current_editor().show_term(i, term)

    def _show(self, field, target, button, whole) -> None:
        pointer = target()
        design = self.document.design
        t = track_key_time(design, self.view.t)
        try:
            tracked = pointer is not None and track_index(design, pointer) >= 0
        except (KeyError, ValueError):
            tracked = False
        keyed = tracked and key_at(design, pointer, t) is not None
        button.setText(key_mark(keyed, tracked))
        button.setChecked(keyed)
        button.setToolTip("Remove the key at the current time" if keyed else
                          "Add a key at the current time" + (" (the value is animated)" if tracked else ""))
        if tracked and whole and hasattr(field, "set_value"):   # (a row without one, the polynomial's
            try:                                 # control values, or of a part, shows them through the animated term)
                field.set_value(animated_value(design, pointer, t))
            except (KeyError, ValueError):
                pass


def _last_tab_stop(field):
    """The last of ``field``'s own widgets that Tab stops at (its box; a vector's z box), or None. A
    widget's children follow it in the focus chain."""
    last, widget = None, field.nextInFocusChain()
    while field.isAncestorOf(widget):
        if widget.focusPolicy() & Qt.TabFocus:
            last = widget
        widget = widget.nextInFocusChain()
    return last


def install_key_buttons(window, auto_key) -> KeyButtons:
    """Key buttons beside the fog settings, the common term fields and each family's fields; the
    document's edit filter turning edits of animated fields into keys."""
    document, view = window.document, window.view
    document.edit_filter = KeyFilter(view, auto_key, window, document.notice.emit)
    keys = KeyButtons(document, view, window.inspector, window.timeline.player)
    panel = window.global_panel
    for name in ("max_distance", "sky_distance", "start_distance", "max_opacity"):
        keys.add(getattr(panel, name), lambda n=name: f"/{n}")
    keys.add(panel.fog_color_row, lambda: "/fog_color")    # (a morph animates the colours too)
    for name, attr in (("color", "ins_color_row"), ("strength", "ins_strength"), ("exponent", "ins_exponent")):
        keys.add(getattr(panel, attr), lambda n=name: f"/inscattering/{n}"
                 if document.design.inscattering is not None else None)

    def term_field(name):
        return lambda: f"/terms/{document.selected}/{name}" if document.selected >= 0 else None

    common = window.inspector.common
    keys.add(common.weight, term_field("weight"))
    keys.add(common.wind, term_field("wind"))
    for kind, editor in window.inspector.editors.items():
        for name, field in editor.fields.items():
            if field.layout() is not None:
                keys.add(field, lambda n=name, k=kind: term_field(n)()
                         if document.selected_term is not None and document.selected_term.type == k else None,
                         whole=name not in getattr(editor, "PER_AXIS", ()))
    return keys
