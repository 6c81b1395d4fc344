"""The editor's time: the timeline and wind docks, the wind arrow, and the Animation menu.

:func:`install_time` adds them to a :class:`~app.mainwindow.MainWindow`. The menu:
Play/Pause (Space), Go to Start (Home), Go to End (End), Previous Key and Next Key (Alt+Left,
Alt+Right: of the selected key's track, or of every track), Previous Frame and Next Frame
(Ctrl+Left, Ctrl+Right: at the rate last given to Make loop or Record), Morph to... (the tracks that
carry this design into another of the same structure, :mod:`fogcore.morph`; the status line
names the tracks it replaced), Make
Loop... (the nearest looping wind or duration, a whole number of frames at the frame rate
it asks, :mod:`fogcore.loop`), Record Animation... (Ctrl+Shift+R, also in File > Export; PNG
frames, GIF or MP4 of the viewport's camera, size and settings, in a worker thread
with a cancellable progress dialog that says the frame and the time left; it asks before
it replaces an earlier recording). Each change to the design is one command on the
undo stack. The methods without dialogs (:meth:`AnimationActions.morph_to`,
:meth:`~AnimationActions.plan_loop`, :meth:`~AnimationActions.record`) are what the
dialogs call, and what the tests drive.
"""
from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QObject, Qt, QUrl
from PySide6.QtGui import QAction, QDesktopServices
from PySide6.QtWidgets import (QComboBox, QDialog, QDialogButtonBox, QFileDialog,
                               QFormLayout, QHBoxLayout, QLabel, QLineEdit, QMenu, QMessageBox, QProgressDialog,
                               QPushButton, QWidget)

import fogcore
from fogcore.animation import INTERPOLATIONS
from fogcore.format_fields import MAX_TIME
from fogcore.keyframes import track_key_time
from fogcore.loop import MODES, plan_loop
from fogcore.morph import StructureError, with_morph
from fogcore.render import FRAME_NAME, MAX_FPS, check_output, check_span, frame_count, frame_time, output_kind

from .document import term_label, track_label
from .export_dialogs import export_stem
from .fields import NumberBox
from .keying import install_key_buttons
from .recording_job import RecordingJob, TimeLeft
from .timeline import MIN_DURATION, TimelinePanel, duration_of
from .wind_overlay import WindOverlay
from .wind_panel import WindPanel

RECORD_KEY = "Ctrl+Shift+R"
"""Record Animation...'s shortcut (Animation menu, File > Export): free among the window's, as Ctrl+E
(Export Viewport Image) is the still's."""


def install_time(window) -> "AnimationActions":
    """Timeline dock (bottom), wind dock (in the column on the right), wind arrow on the viewport, key
    buttons beside the panels' numeric fields, Animation menu."""
    window.timeline = TimelinePanel(window.document, window.view, window.viewport)
    window.add_dock("Timeline", window.timeline, Qt.BottomDockWidgetArea)
    window.wind_panel = WindPanel(window.document, window.view, window.timeline.auto_key)
    window.add_dock("Wind", window.wind_panel, Qt.RightDockWidgetArea)
    window.wind_overlay = WindOverlay(window.viewport, window.document, window.view)
    window.key_buttons = install_key_buttons(window, window.timeline.auto_key)
    window.animation = AnimationActions(window)
    return window.animation


class AnimationActions(QObject):
    def __init__(self, window):
        super().__init__(window)
        self.window = window
        self.document, self.view, self.player = window.document, window.view, window.timeline.player
        self.job: RecordingJob | None = None
        self._job_ended = True      # the last job said done (its thread may still be returning)
        self.open_result = True            # show the recording in the system viewer when done
        menu = QMenu("&Animation", window)
        window.menuBar().insertMenu(window.help_menu.menuAction(), menu)     # Help stays the last
        self.play_action = self._add(menu, "&Play / Pause", self.player.toggle, "Space")
        self._add(menu, "Go to &Start", self.player.stop, "Home")
        self._add(menu, "Go to &End", self.player.go_to_end, "End")
        self._add(menu, "Pre&vious Key", lambda: window.timeline.jump_to_key(-1), "Alt+Left")
        self._add(menu, "Ne&xt Key", lambda: window.timeline.jump_to_key(1), "Alt+Right")
        self._add(menu, "Previous &Frame", lambda: window.timeline.step_frame(-1), "Ctrl+Left")   # After
        self._add(menu, "Next Fr&ame", lambda: window.timeline.step_frame(1), "Ctrl+Right")       # Effects' keys
        menu.addSeparator()
        self._add(menu, "&Morph to...", self.morph_dialog)
        self._add(menu, "Make &Loop...", self.loop_dialog)
        self.record_action = self._add(menu, "&Record Animation...", self.record_dialog, RECORD_KEY)
        self.record_action.setStatusTip("Render PNG frames, a GIF or an MP4 of the viewport's camera, size and "
                                        "settings over a time range")
        window.export_menu.addSeparator()
        window.export_menu.addAction(self.record_action)     # the same action: File > Export lists it too

    @property
    def fps(self) -> float:
        """The frame rate last given to Make loop or Record (not saved; the timeline's DEFAULT_FPS at
        first): their dialogs start at it, and the timeline's dragged keys land on its frames. Kept by
        the key strip, which snaps to it."""
        return self.window.timeline.strip.fps

    @fps.setter
    def fps(self, fps: float) -> None:
        self.window.timeline.strip.fps = fps

    def _add(self, menu, text, slot, shortcut=None) -> QAction:
        action = QAction(text, self.window)
        if shortcut:
            action.setShortcut(shortcut)
            action.setShortcutContext(Qt.WindowShortcut)
        action.triggered.connect(slot)
        menu.addAction(action)
        return action

    # --- morph -------------------------------------------------------------------

    def morph_to(self, path, t0: float, t1: float, interpolation: str = "linear") -> None:
        """Add the tracks that carry the design into the one at ``path`` between ``t0`` and ``t1`` s.
        Raises DesignError (a file that does not load, or of another structure: the message names
        the first difference) or ValueError (a bad span). The status line says how many tracks it made
        and names those it replaced (a track already on a field the morph animates goes)."""
        target, before = fogcore.load(path), self.document.design
        try:
            morphed = with_morph(before, target, t0, t1, interpolation)
        except StructureError as error:
            raise StructureError(f"{path}: {error}") from None
        self.document.apply(morphed, f"Morph to {Path(path).name}")
        self.window.statusBar().showMessage(morph_text(before, morphed, Path(path).name, t0, t1), 15000)

    def morph_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self.window, "Morph to design", self.window._folder(),
                                              "Fog designs (*.json);;All files (*)")
        if not path:
            return
        dialog, form = _dialog(self.window, f"Morph to {Path(path).name}")
        now = track_key_time(self.document.design, self.view.t)   # in a loop where the tracks read the
        t0 = _seconds(now)                                        # time, as a key made now: the loop keeps
        t1 = _seconds(max(now + 5.0, duration_of(self.document.design)))     # its length
        how = QComboBox()
        how.addItems(INTERPOLATIONS)
        form.addRow("From (this design)", t0)
        form.addRow("To (the other)", t1)
        form.addRow("Interpolation", how)
        if not _accepted(dialog, form):
            return
        try:
            self.morph_to(path, t0.value(), t1.value(), how.currentText())
        except (fogcore.DesignError, ValueError) as error:
            self.window.show_error("Cannot morph", error)

    # --- loop --------------------------------------------------------------------

    def plan_loop(self, duration: float, mode: str = "speed", fps: float | None = None):
        """The nearest loop (:func:`fogcore.loop.plan_loop`), a whole number of frames at ``fps``; its
        lines name the tracks as the key strip does (``rolling wall control``, not /terms/4/control) and
        the terms as the term list does (``point 2``, not term 1 (point))."""
        design = self.document.design
        return plan_loop(design, duration, mode, fps=fps, track_name=lambda target: track_label(design, target),
                         term_name=lambda i: term_label(design.terms[i], i))

    def apply_loop(self, plan) -> None:
        """Apply ``plan`` (one undo step) and say in the status bar what it made, and what does not loop."""
        self.document.apply(plan.apply(self.document.design), f"Make loop of {plan.duration:g} s")
        self.window.statusBar().showMessage(
            f"Made a loop of {plan.duration:g} s, the wind x {plan.scale:.4g}; {loop_verdict(plan, listed=False)}", 10000)

    def loop_dialog(self) -> None:
        dialog, form = _dialog(self.window, "Make loop")
        duration = _seconds(duration_of(self.document.design), low=MIN_DURATION)
        mode = QComboBox()
        mode.addItems(MODES)
        fps = _fps_box(self.fps)
        fps.setToolTip("The frame rate you will record at: the loop is a whole number of frames, so the "
                       "recording's last frame runs into its first without a seam")
        result = QLabel()
        result.setWordWrap(True)
        result.setMinimumWidth(420)
        form.addRow("Duration", duration)
        form.addRow("Change", mode)
        form.addRow("Frames per second", fps)
        form.addRow(result)
        found = {}

        def update():
            plan = found["plan"] = self.plan_loop(duration.value(), mode.currentText(), fps.value())
            frames = round(plan.duration * fps.value())
            lines = [f"duration {plan.duration:.6g} s ({frames} frame{'s' * (frames != 1)}), wind x {plan.scale:.4g}",
                     loop_verdict(plan)]
            lines += list(plan.blockers) + list(plan.jumps)
            result.setText("\n".join(lines))
            _fit_height(dialog)

        for box in (duration, fps):
            box.valueChanged.connect(update)
        mode.currentIndexChanged.connect(update)
        update()
        if _accepted(dialog, form):
            self.fps = fps.value()
            self.apply_loop(found["plan"])

    # --- record ------------------------------------------------------------------

    def record(self, out, start: float, duration: float, fps: float, size=None) -> RecordingJob:
        """Start recording the viewport's camera, size (or ``size``) and settings into ``out``;
        returns the running job (its ``done(ok, message)`` says how it ended)."""
        if self.job is not None and self.job.isRunning():
            if not self._job_ended:
                raise RuntimeError("a recording is already running")
            self.job.wait()    # it said done (a queued signal) and is only returning from its thread
        if self.view.scene is None:
            raise ValueError("open a scene first: the recording shows the fog on it")
        try:
            check_output(out)
        except ValueError as error:
            raise ValueError(f"{out}: {error}" if str(out).strip() else str(error)) from None
        try:
            total = check_span(start, duration, fps)
        except ValueError as error:
            raise ValueError(f"a recording of {duration:g} s from {start:g} s: {error}") from None
        size = tuple(size or self.window.viewport.frame_size())
        times = [(k, frame_time(start, fps, k)) for k in range(total)]
        self.job = RecordingJob(self.document.design, self.view.scene, self.view.camera.camera(), size,
                                self.view.settings, times, str(out), fps, self)
        self._job_ended = False
        self.job.done.connect(self._on_recorded)
        self.job.start()
        return self.job

    def stop_recording_for_close(self) -> bool:
        """Before the window closes: a running recording is stopped (asked first) and waited for, so
        its file is closed with the frames so far (a thread left running when the window goes aborts
        the process, and leaves only the temporary file). False: the user keeps the window open."""
        if self.job is None or not self.job.isRunning():
            return True
        answer = QMessageBox.question(
            self.window, "Recording", f"A recording into {self.job.out} is running. Stop it and close? "
            "The frames recorded so far are kept.", QMessageBox.Yes | QMessageBox.Cancel, QMessageBox.Cancel)
        if answer == QMessageBox.Cancel:
            return False
        self.open_result = False
        self.job.cancel()
        self.job.wait()
        return True

    def _on_recorded(self, ok: bool, message: str) -> None:
        self._job_ended = True
        self.window.statusBar().showMessage(message, 8000)
        if not ok and self.job.stats is None:          # failed (a cancel has stats): not only for 8 s
            self.window.show_error("Recording failed", message)
        if ok and self.open_result:
            QDesktopServices.openUrl(QUrl.fromLocalFile(str(self.job.out)))

    def record_dialog(self) -> None:
        dialog, form = _dialog(self.window, "Record")
        out = QLineEdit(str(Path(self.window._folder()) / f"{export_stem(self.window)}.mp4"))   # as exports name theirs
        browse = QPushButton("...")
        browsed = []              # the file dialog's choices: it asked before replacing a file

        def choose():
            chosen = QFileDialog.getSaveFileName(dialog, "Record to", out.text(),
                                                 "MP4 video (*.mp4);;GIF (*.gif);;PNG frames (folder) (*)")[0]
            if chosen:
                browsed.append(chosen)
                out.setText(chosen)

        browse.clicked.connect(choose)
        row = QWidget()
        line = QHBoxLayout(row)
        line.setContentsMargins(0, 0, 0, 0)
        line.addWidget(out, 1)
        line.addWidget(browse)
        start = _seconds(0.0, low=-MAX_TIME)          # as fogdesign animate --start: before 0 s too
        duration = _seconds(duration_of(self.document.design))
        fps = _fps_box(self.fps)
        w, h = self.window.viewport.frame_size()
        w, h = w - w % 2, h - h % 2                    # an MP4 needs an even width and height
        form.addRow("File or folder", row)
        form.addRow("Start", start)
        form.addRow("Duration", duration)
        form.addRow("Frames per second", fps)
        form.addRow(QLabel(f"{w}x{h}, the viewport's camera and render settings ({self.view.settings.method})"))
        seam = QLabel()
        seam.setWordWrap(True)
        form.addRow(seam)

        def update_seam():
            text = loop_seam_warning(self.document.design, duration.value(), fps.value())
            seam.setText(text)
            seam.setVisible(bool(text))
            _fit_height(dialog)

        for box in (duration, fps):
            box.valueChanged.connect(update_seam)
        update_seam()
        if not _accepted(dialog, form):
            return
        self.fps = fps.value()
        replaced = replaced_text(out.text(), frame_count(duration.value(), fps.value()))
        if replaced and not (out.text() in browsed and output_kind(out.text()) != "folder") and QMessageBox.question(
                self.window, "Record", replaced, QMessageBox.Yes | QMessageBox.Cancel,
                QMessageBox.Cancel) != QMessageBox.Yes:
            return
        try:
            job = self.record(out.text(), start.value(), duration.value(), fps.value(), (w, h))
        except (ValueError, RuntimeError) as error:
            self.window.show_error("Cannot record", error)
            return
        name, left = Path(job.out).name, TimeLeft(len(job.times))
        progress = QProgressDialog(progress_text(name, 0, len(job.times), None), "Cancel", 0, len(job.times),
                                   self.window)
        progress.setWindowTitle("Record")
        progress.setWindowModality(Qt.WindowModal)
        progress.canceled.connect(job.cancel)

        def advance(n, total):
            progress.setValue(n)
            progress.setLabelText(progress_text(name, n, total, left.after(n)))

        job.progress.connect(advance)
        job.done.connect(lambda _ok, _m: progress.close())
        progress.show()


def morph_text(before, after, name: str, t0: float, t1: float) -> str:
    """The status line after a morph into ``name`` from ``t0`` to ``t1`` s: the tracks it made, and the
    tracks of ``before`` it replaced by name (``replaced 2 tracks: rolling wall control, fog colour``),
    which went without a word."""
    old = {track.target: track for track in before.animation.tracks} if before.animation is not None else {}
    made = [track for track in after.animation.tracks if old.get(track.target) != track]
    replaced = [track_label(before, track.target) for track in made if track.target in old]
    text = f"Morph to {name} from {t0:g} s to {t1:g} s: {len(made)} track{'s' * (len(made) != 1)}"
    if replaced:
        many = len(replaced) != 1
        text += (f"; replaced {len(replaced)} track{'s' * many}: {', '.join(replaced)} "
                 f"(Undo brings {'them' if many else 'it'} back)")
    return text


def progress_text(name: str, done: int, total: int, left: float | None) -> str:
    """The Record progress dialog's line: where, which frame, and the time ``left`` (s, :class:`TimeLeft`;
    None: not known yet, "estimating…"), as ``fogdesign animate``'s bar shows it."""
    if done == 0:
        return f"Recording {name}: {total} frames"
    return f"Recording {name}: frame {done} of {total}, " + (
        "estimating…" if left is None else f"{_duration_text(left)} left")


def _duration_text(seconds: float) -> str:
    """``8 s``, ``3 min 05 s``, ``1 h 02 min``."""
    s = int(round(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


def replaced_text(out: str, frames: int) -> str:
    """The question to ask before a recording of ``frames`` frames into ``out`` replaces an earlier one
    ('' when nothing is there): a file is replaced whole; in a folder the new frames replace theirs
    and later ones stay, which would leave a mix of two recordings."""
    if not out.strip() or frames < 1:        # refused by record() itself
        return ""
    path = Path(out)
    if output_kind(out) != "folder":
        return f"{path.name} exists. Replace it with the new recording?" if path.is_file() else ""
    prefix = FRAME_NAME.split("{")[0]        # frame_
    old = [int(p.stem[len(prefix):]) for p in path.glob(f"{prefix}*.png")
           if p.stem[len(prefix):].isdigit()] if path.is_dir() else []
    if not old:
        return ""
    after = [k for k in old if k >= frames]
    kept = (f", and the {len(after)} after frame {frames - 1} stay: a mix of two recordings (give an empty "
            "folder to keep them apart)" if after else "")
    return (f"{path.name} holds {len(old)} PNG frames of an earlier recording. The new one writes frames 0 "
            f"to {frames - 1} over them{kept}. Record into it?")


def loop_verdict(plan, listed: bool = True) -> str:
    """One line on a Make loop plan: seamless, or why not. The dialog (``listed``) shows the parts
    that cannot loop under this line, so it counts them; the status bar (not ``listed``) names the
    first and how many more. Either way the periods' miss is said apart from those parts: 'largest
    miss 0 of a period' read as seamless beside the terms listed under it that are not."""
    if plan.seamless():
        return "seamless"
    periods = ("the periodic terms loop" if plan.phase_error <= 1e-6
               else f"the periodic terms miss by {plan.phase_error:.3g} of a period")
    problems = [*plan.blockers, *plan.jumps]
    if not problems:
        return f"not seamless: {periods}"
    if listed:
        n = len(problems)
        return f"not seamless: {n} part{'s' * (n != 1)} cannot loop (below); {periods}"
    more = f" (and {len(problems) - 1} more: Make Loop lists them)" if len(problems) > 1 else ""
    return f"not seamless: {problems[0]}{more}"


def loop_seam_warning(design, duration: float, fps: float) -> str:
    """A looping design recorded over a whole number of its loops plays round only when that span is a
    whole number of frames (frame k at k / fps): else the line saying how many frames it is and what
    makes it whole; '' when it is whole, or the design does not loop or the span is not its loops."""
    animation = design.animation
    if animation is None or not animation.loop or duration <= 0:
        return ""
    loops = duration / animation.duration
    frames = duration * fps
    if abs(loops - round(loops)) > 1e-9 or round(loops) < 1 or abs(frames - round(frames)) < 1e-6:
        return ""
    return (f"{duration:g} s at {fps:g} fps is {frames:.4g} frames: played round, the recording jumps where it "
            f"starts again. Animation > Make loop at {fps:g} fps makes the loop a whole number of frames.")


def _dialog(parent, title):
    dialog = QDialog(parent)
    dialog.setWindowTitle(title)
    return dialog, QFormLayout(dialog)


def _fit_height(dialog) -> None:
    """Grow a shown dialog to the height its rows need at its width: Qt grows a window by its rows'
    heights at their widest, so a word-wrapped line that got longer (Make loop's verdict, Record's
    seam warning) was cut off at its top and bottom."""
    if dialog.isVisible():
        dialog.layout().activate()
        dialog.resize(dialog.width(), max(dialog.height(), dialog.heightForWidth(dialog.width())))


def _accepted(dialog, form) -> bool:
    """Add OK and Cancel under the rows and run the dialog."""
    buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
    buttons.accepted.connect(dialog.accept)
    buttons.rejected.connect(dialog.reject)
    form.addRow(buttons)
    return dialog.exec() == QDialog.Accepted


class RateBox(NumberBox):
    """Frames per second as ``fogdesign animate --fps`` takes them, video's 23.976 and 29.97 included
    (the box took whole numbers only), shown without trailing zeros: ``24``, ``29.97``."""

    def textFromValue(self, value: float) -> str:  # noqa: N802 (Qt's name)
        return f"{value:.{self.decimals()}f}".rstrip("0").rstrip(".")


def _fps_box(value: float) -> RateBox:
    """Frames per second, 0.001 to ``fogdesign animate``'s 240."""
    box = RateBox()
    box.setObjectName("fps")
    box.setDecimals(3)
    box.setRange(0.001, MAX_FPS)
    box.setValue(value)
    return box


def _seconds(value: float, low: float = 0.0) -> NumberBox:
    spin = NumberBox()
    spin.setRange(low, MAX_TIME)
    spin.setDecimals(2)
    spin.setSuffix(" s")
    spin.setValue(value)
    return spin
