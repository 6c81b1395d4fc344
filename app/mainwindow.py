"""The editor's main window: the viewport on the left, most of the window; one column of docks on
the right (the term list over the Inspector, the Fog settings and the Wind as tabs behind it); the
timeline under the viewport; file menu, undo/redo, drag and drop, unsaved-changes prompt."""
from __future__ import annotations

import errno
import sys
import traceback
from pathlib import Path

from PySide6.QtCore import QEvent, QObject, QSignalBlocker, Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (QAbstractButton, QAbstractItemView, QAbstractSlider, QAbstractSpinBox, QApplication,
                               QComboBox, QDialog, QDockWidget, QFileDialog, QGroupBox, QLabel, QLineEdit, QMainWindow,
                               QMessageBox, QScrollArea, QTabWidget, QToolBar, QWidget)

import numpy as np

import fogcore
from fogcore import DesignError, FogDesign
from fogcore.families.base import MAX_LENGTH
from fogcore.presets import REFERENCE_BOUNDS, instantiate, starter
from fogcore.render import write_png

from . import design_scenes, term_clipboard
from .animation_menu import install_time
from .camera import FLY_SPEED_RANGE, scene_length_precision
from .document import Document
from .editor_settings import settings
from .export_dialogs import add_export_menu
from .file_kinds import is_design, json_object, other_kind
from .export_shader_dialog import add_shader_export_menu
from .export_scene_dialogs import add_scene_export_menu
from .fields import DecadesSpinBox, NumberBox, set_spin
from .global_panel import GlobalPanel
from .inspector import InspectorPanel
from .literal_text import menu_text
from .preset_gallery import PresetGallery
from .quick_start import show_quick_start
from .recovery import Autosaver, RecoveryError, read_session
from .scene_dialog import choose_scene
from .scene_fit import fit_to_open_scene
from .term_list import TermListPanel
from .view_state import ViewState
from .viewport import RENDERING_FULL, Viewport

DESIGN_FILTER = "Fog designs (*.json *.fog.json);;All files (*)"
SCENE_FILTER = "Scenes and meshes (*.json *.glb *.gltf *.obj *.ply *.stl *.off);;Scene JSON (*.json);;All files (*)"
VIEWS = [("Final image", "final"), ("Transmittance", "transmittance"), ("Optical depth", "optical_depth"),
         ("Density slice", "density_slice"), ("Scene only", "scene")]
MAX_RECENT = 8


def starter_design(scene=None, preset: str | None = None) -> FogDesign:
    """What File > New opens (``preset`` None: a light haze and some ground fog,
    :func:`fogcore.presets.starter`), or File > New from Preset (``preset``: its name,
    :func:`fogcore.presets.instantiate`), fitted to ``scene`` (a fogcore.scene.Scene; None: as over the
    bundled countryside). DesignError for a scene so large (1e12 units) the fog leaves the format's bounds."""
    bounds = scene.bounds if scene is not None else None
    eye = scene.camera().eye if scene is not None else None
    if preset is not None:
        return instantiate(preset, bounds if bounds is not None else REFERENCE_BOUNDS, eye)
    return starter() if scene is None else starter(bounds, eye)


#: The first-run width (px) of the column of docks on the right: the Inspector's widest fields
#: (394 px) and a scroll bar; at 1280 x 720 the viewport gets 844 px of the width (66 %).
COLUMN_WIDTH = 430
#: The first-run height (px) of the term list's dock, its title bar aside: six terms and the buttons.
TERMS_HEIGHT = 150


def first_run_size(width: int, height: int) -> tuple[int, int]:
    """The window's first size on a screen of ``width`` x ``height`` free pixels: 90 % of it (at
    most 1920 x 1200), or all of a screen under 1600 x 900, where a margin squeezes the viewport
    between the docks (1152 x 648 on 1280 x 720 left it 332 px wide)."""
    if width < 1600 or height < 900:
        return width, height
    return min(int(width * 0.9), 1920), min(int(height * 0.9), 1200)


def load_scene(path, up=None):
    from fogcore.scene import load_scene as load

    return load(path, up=up)


class MainWindow(QMainWindow):
    def __init__(self, document: Document | None = None, parent=None):
        super().__init__(parent)
        self.document = document or Document(starter_design(), parent=self)  # deleted with the window
        # (the starter or a preset's design as made here, by File > New or New from Preset, its preset's name
        # or None): while it is shown untouched, a scene opened over it gets one of its own (:meth:`open_scene`);
        # (None, None): the window opened with a document of its own
        self._starter = (self.document.design if document is None else None, None)
        self.view = ViewState(self)  # render settings, camera, time and scene: not part of the document
        self.setAcceptDrops(True)
        self._fit_to_screen()
        self.viewport = Viewport(self.document, self.view)
        self.setCentralWidget(self.viewport)
        self.term_list = TermListPanel(self.document, self.view)
        self.global_panel = GlobalPanel(self.document, self.view)
        self.inspector = InspectorPanel(self.document, self.view)
        self.add_dock("Terms", self.term_list, Qt.RightDockWidgetArea)
        self.add_dock("Inspector", _scroll(self.inspector), Qt.RightDockWidgetArea)
        self.add_dock("Fog settings", _scroll(self.global_panel), Qt.RightDockWidgetArea)
        # the column the window's whole height, the timeline under the viewport alone
        self.setCorner(Qt.BottomRightCorner, Qt.RightDockWidgetArea)
        self.setTabPosition(Qt.RightDockWidgetArea, QTabWidget.North)   # tabs on top, where they are seen
        self.autosaver = Autosaver(self.document, self.view, self, kept_view=self._kept_view)
        self.statusBar()   # made now: made by the first message, it took 22 px from the docks and the viewport then
        self._build_actions()
        self.panel_keys = PanelKeys(self)
        self._build_toolbar()
        install_time(self)  # timeline and wind docks, wind arrow, Animation menu (app/animation_menu.py)
        self._first_run_layout()
        self.document.selection_changed.connect(lambda _i: self._show_inspector())
        self.document.path_changed.connect(lambda _p: self._update_title())
        self.document.modified_changed.connect(lambda _m: self._update_title())
        self.view.scene_changed.connect(lambda _s: self._update_cameras())
        self.view.scene_changed.connect(self._slice_precision)
        self.viewport.status_message.connect(self._viewport_status)
        self.viewport.slow_frame_done.connect(self._slow_frame_done)
        self.document.notice.connect(lambda text: self.statusBar().showMessage(text, 8000))
        self.autosaver.failed.connect(lambda text: self.statusBar().showMessage(text, 20000))
        self._update_title()
        self._update_cameras()
        self._restore_layout()

    def _viewport_status(self, text: str) -> None:
        """The viewport's message on the status bar (6 s; "": cleared), painted now, not at the next
        event-loop turn: "Rendering full quality..." comes just before a frame that blocks the loop."""
        self.statusBar().showMessage(text, 6000)
        self.statusBar().repaint()

    def _slow_frame_done(self, text: str) -> None:
        """The time of the slow frame announced as "Rendering full quality...", in its place; a message
        shown since (the edit that asked for the frame: "Placed point 5 at ...") is left standing."""
        if self.statusBar().currentMessage() == RENDERING_FULL:
            self._viewport_status(text)

    def _fit_to_screen(self) -> None:
        """The first-run size, :func:`first_run_size` of the screen's available area."""
        screen = self.screen().availableGeometry() if self.screen() is not None else None
        if screen is None:
            self.resize(1500, 900)
            return
        self.resize(*first_run_size(screen.width(), screen.height()))

    def _first_run_layout(self) -> None:
        """The docks before a saved layout is restored (:meth:`_restore_layout`): one column on the
        right, :data:`COLUMN_WIDTH` wide, the Terms (:data:`TERMS_HEIGHT`) over the Inspector,
        the Fog settings and the Wind as tabs behind the Inspector, the timeline under the viewport.
        A graphics tool gives the viewport most of the window: the Terms and Fog settings on the left
        and the Inspector on the right left it 460 x 447 px of a 1280 x 720 window (36 % of the width),
        908 px of 1728 at 1920 x 1080's first run. A tall editor (a line's, a polynomial's) scrolls in
        the Inspector at 1280 x 720."""
        terms, inspector, fog, wind = (self.findChild(QDockWidget, name)
                                       for name in ("Terms", "Inspector", "Fog settings", "Wind"))
        self.tabifyDockWidget(inspector, fog)
        self.tabifyDockWidget(fog, wind)
        inspector.raise_()
        self.resizeDocks([terms], [COLUMN_WIDTH], Qt.Horizontal)
        self.resizeDocks([terms], [TERMS_HEIGHT], Qt.Vertical)   # (else Qt shares out the height by size hints)

    def _show_inspector(self) -> None:
        """A term selected (in the list, the viewport, by Add or an undo): the Inspector's tab to the front,
        where it is a tab behind the Fog settings or the Wind, so that the term's fields show."""
        inspector = self.findChild(QDockWidget, "Inspector")
        if self.tabifiedDockWidgets(inspector):
            inspector.raise_()

    def _restore_layout(self) -> None:
        """The window's size, position and docks as the user left them (QSettings), over the first-run
        layout."""
        store = settings()
        geometry, state = store.value("window/geometry"), store.value("window/state")
        if geometry is not None:
            self.restoreGeometry(geometry)
        if state is not None:
            self.restoreState(state)

    def _save_layout(self) -> None:
        store = settings()
        store.setValue("window/geometry", self.saveGeometry())
        store.setValue("window/state", self.saveState())
        store.sync()

    def add_dock(self, title: str, widget, area) -> QDockWidget:
        """``widget`` in a dock named ``title`` (its object name too: the saved layout's key) in ``area``,
        movable and floatable, never closed (no panel can be lost)."""
        dock = Dock(title, self)
        dock.setObjectName(title)
        dock.setWidget(widget)
        dock.setFeatures(QDockWidget.DockWidgetMovable | QDockWidget.DockWidgetFloatable)
        self.addDockWidget(area, dock)
        return dock

    # --- actions -------------------------------------------------------------

    def _action(self, menu, text, slot, shortcut=None, tip=""):
        action = QAction(text, self)
        if shortcut is not None:
            action.setShortcut(shortcut)
        action.setStatusTip(tip)
        action.triggered.connect(slot)
        menu.addAction(action)
        return action

    def _build_actions(self):
        bar = self.menuBar()
        file = bar.addMenu("&File")
        self.new_action = self._action(file, "&New", self.new, QKeySequence.New)
        self.new_preset_action = self._action(file, "New from &Preset...", lambda: self.new_from_preset(),
                                              "Ctrl+Shift+N", "Start from a ready-made fog fitted to the scene")
        self.open_action = self._action(file, "&Open...", self.open_dialog, QKeySequence.Open)
        self.recent_menu = file.addMenu("Open &Recent")
        self.recent_menu.aboutToShow.connect(self._fill_recent)
        self._action(file, "Open S&cene...", self.open_scene_dialog, "Ctrl+Shift+O",
                     "Load the scene (terrain, cameras) the fog is shown on")
        file.addSeparator()
        self.save_action = self._action(file, "&Save", self.save, QKeySequence.Save)
        self.save_as_action = self._action(file, "Save &As...", self.save_as, QKeySequence.SaveAs)
        self.revert_action = self._action(file, "Re&vert", self.revert, None, "Reload the design from its file")
        self.export_action = self._action(file, "&Export Viewport Image...", self.export_image, "Ctrl+E",
                                          "Save the viewport's view as a PNG: full quality, without the gizmos")
        self.export_menu = add_export_menu(self, file)     # (the Animation menu adds Record Animation... to it)
        add_scene_export_menu(self, self.export_menu)
        add_shader_export_menu(self, self.export_menu)
        file.addSeparator()
        self.quit_action = self._action(file, "&Quit", self.close, QKeySequence.Quit)
        edit = bar.addMenu("&Edit")
        self.undo_action = self.document.undo_stack.createUndoAction(self, "&Undo")
        self.undo_action.setShortcut(QKeySequence.Undo)
        self.redo_action = self.document.undo_stack.createRedoAction(self, "&Redo")
        self.redo_action.setShortcut(QKeySequence.Redo)
        edit.addAction(self.undo_action)
        edit.addAction(self.redo_action)
        edit.addSeparator()
        self.cut_action = self._action(edit, "Cu&t Term", lambda: self._clipboard(True), QKeySequence.Cut,
                                       "Remove the selected term and put it on the clipboard (as JSON)")
        self.copy_action = self._action(edit, "&Copy Term", lambda: self._clipboard(False), QKeySequence.Copy,
                                        "Put the selected term on the clipboard, as the JSON a design file holds")
        self.paste_action = self._action(edit, "&Paste Terms", self._paste, QKeySequence.Paste,
                                         "Insert the clipboard's terms (a term's JSON, a list of them or a "
                                         "design) after the selected term")
        edit.addAction(self.term_list.remove_action)
        self.document.selection_changed.connect(self._enable_term_actions)
        self._enable_term_actions()
        design = bar.addMenu("&Design")
        self.fit_action = self._action(design, "&Fit to Scene", self.fit_to_scene, None,
                                       "Move and rescale the design so its fog fills the open scene "
                                       "(nothing when it already fits)")
        view = bar.addMenu("&View")
        self._action(view, "&Frame Scene", self.viewport.frame_all, "F")
        self.fly_action = self._action(view, "F&ly Mode (WASD + mouse)", lambda on: self.viewport.set_fly(on), "Tab")
        self.fly_action.setCheckable(True)
        self.cameras_menu = view.addMenu("&Cameras")
        view.addSeparator()
        self.view_actions = {}
        for i, (label, key) in enumerate(VIEWS):
            a = self._action(view, label, lambda _=False, k=key: self.view.set_render(view=k), f"Ctrl+{i + 1}")
            a.setCheckable(True)
            self.view_actions[key] = a
        self.view.settings_changed.connect(self._on_view_change)
        self._on_view_change(self.view.settings)
        self.help_menu = bar.addMenu("&Help")      # the last (the Animation menu goes before it)
        self.quick_start_action = self._action(self.help_menu, "&Quick Start", lambda: show_quick_start(self), "F1",
                                               "The five steps from an empty design to an exported fog")

    def _build_toolbar(self):
        bar = QToolBar("Viewport")
        bar.setObjectName("viewport-toolbar")
        self.addToolBar(Qt.TopToolBarArea, bar)
        bar.addWidget(QLabel(" View "))
        self.view_combo = QComboBox()
        self.view_combo.setToolTip("What the viewport shows: the fogged image, the transmittance (grey = share of "
                                   "light through the fog), the optical depth, a density slice or the bare scene")
        for label, key in VIEWS:
            self.view_combo.addItem(label, key)
        self.view_combo.currentIndexChanged.connect(lambda: self.view.set_render(view=self.view_combo.currentData()))
        bar.addWidget(self.view_combo)
        self.slice_axis = QComboBox()
        self.slice_axis.addItems(["x", "y", "z"])
        self.slice_axis.setToolTip("The world axis the density slice is across (Density slice view)")
        self.slice_axis.currentTextChanged.connect(lambda a: self.view.set_render(slice_axis=a))
        bar.addWidget(QLabel(" slice "))
        bar.addWidget(self.slice_axis)
        self.slice_value = NumberBox()
        self.slice_value.setRange(-MAX_LENGTH, MAX_LENGTH)          # as --slice: any coordinate a design holds
        self.slice_value.setSuffix(" m")
        self.slice_value.setToolTip("Where the density slice cuts its axis (scene units, here metres)")
        self.slice_value.valueChanged.connect(lambda v: self.view.set_render(slice_value=v))
        bar.addWidget(self.slice_value)
        bar.addSeparator()
        bar.addWidget(QLabel(" Camera "))
        self.camera_combo = QComboBox()
        self.camera_combo.setMinimumWidth(120)
        self.camera_combo.setToolTip("Go to one of the scene's cameras (from its glTF or scene JSON; keys 1 to 9)")
        self.camera_combo.activated.connect(self._on_camera_pick)
        self.viewport.camera_bookmark.connect(self._show_camera_name)
        bar.addWidget(self.camera_combo)
        bar.addAction(self.fly_action)
        bar.addWidget(QLabel(" speed "))
        self.speed = DecadesSpinBox(*FLY_SPEED_RANGE)
        self.speed.setValue(self.viewport.camera.speed)
        self.speed.setSuffix(" m/s")
        self.speed.setToolTip("Fly-mode speed (scene units per second, here m/s; set from the scene's size when "
                              "it opens; Ctrl + wheel changes it)")
        self.speed.valueChanged.connect(self.viewport.set_fly_speed)
        self.viewport.fly_speed_changed.connect(lambda speed: set_spin(self.speed, speed))
        bar.addWidget(self.speed)
        frame = QAction("Frame", self)
        frame.setToolTip("Frame the whole scene (F)")
        self.fly_action.setToolTip("Fly mode: look with a left drag, move with W A S D, E and Q (Tab)")
        frame.triggered.connect(self.viewport.frame_all)
        bar.addAction(frame)
        self._on_view_change(self.view.settings)

    def _on_view_change(self, settings):
        for key, action in getattr(self, "view_actions", {}).items():
            action.setChecked(key == settings.view)
        if hasattr(self, "view_combo"):
            self.view_combo.blockSignals(True)
            self.view_combo.setCurrentIndex(max(self.view_combo.findData(settings.view), 0))
            self.view_combo.blockSignals(False)
            slicing = settings.view == "density_slice"
            with QSignalBlocker(self.slice_axis), QSignalBlocker(self.slice_value):   # what is drawn
                self.slice_axis.setCurrentText(settings.slice_axis)
                self.slice_value.setValue(settings.slice_value)
            self.slice_axis.setEnabled(slicing)
            self.slice_value.setEnabled(slicing)

    def _slice_precision(self, scene) -> None:
        """The slice box in the scene's length precision (a 20 cm tabletop: 0.1 mm, 2 mm a step)."""
        decimals, step = scene_length_precision(scene)
        self.slice_value.blockSignals(True)
        self.slice_value.setDecimals(max(2, decimals))
        self.slice_value.setSingleStep(step)
        self.slice_value.setValue(self.view.settings.slice_value)     # the plane's own, not the box's rounding
        self.slice_value.blockSignals(False)

    def _enable_term_actions(self, *_) -> None:
        """Cut and Copy act on the selected term: greyed out while none is."""
        selected = self.document.selected_term is not None
        self.cut_action.setEnabled(selected)
        self.copy_action.setEnabled(selected)

    def _clipboard(self, cut: bool) -> None:
        self.statusBar().showMessage(term_clipboard.copy_selected(self.document, cut), 5000)

    def _paste(self) -> None:
        try:
            self.statusBar().showMessage(term_clipboard.paste(self.document), 5000)
        except DesignError as error:
            self.statusBar().showMessage(str(error), 10000)

    def _update_cameras(self):
        scene = self.view.scene
        cameras = dict(getattr(scene, "cameras", {}) or {}) if scene is not None else {}
        self.cameras_menu.clear()
        self.camera_combo.clear()
        for i, (name, cam) in enumerate(cameras.items()):
            self.camera_combo.addItem(name, name)
            # the viewport's key for it in the shortcut column (keys 1 to 9: the scene's first nine cameras)
            a = self.cameras_menu.addAction(menu_text(name) + (f"\t{i + 1}" if i < 9 else ""))
            a.triggered.connect(lambda _=False, c=cam: self.viewport.go_to_camera(c))
        self.cameras_menu.setEnabled(bool(cameras))
        self.camera_combo.setEnabled(bool(cameras))
        self.camera_combo.setPlaceholderText("(moved)" if cameras else "(none)")
        self._show_camera_name(self.viewport.shown_camera)   # the scene's default, whichever camera it is

    def _show_camera_name(self, name: str) -> None:
        """The Camera box names the scene camera the view is at, or says "(moved)" once an orbit, pan,
        zoom, fly or Frame took it off every camera (it showed the first camera's name whatever the view)."""
        self.camera_combo.setCurrentIndex(self.camera_combo.findData(name) if name else -1)

    def _on_camera_pick(self, index):
        scene = self.view.scene
        cam = getattr(scene, "cameras", {}).get(self.camera_combo.itemData(index))
        if cam is not None:
            self.viewport.go_to_camera(cam)

    def _update_title(self):
        self.setWindowTitle(f"{self.document.display_name()}[*] - fogdesign")
        self.setWindowModified(self.document.is_modified())
        self.revert_action.setEnabled(bool(self.document.path))

    # --- files -----------------------------------------------------------------

    def show_error(self, title, error) -> None:
        """``error`` (its ``problems``, else its text) in a message box titled ``title``; the status line's
        message goes first (after a failed export it still said the last one's "Exported ... to ...")."""
        self.statusBar().clearMessage()
        problems = getattr(error, "problems", None) or [str(error)]
        box_text = "\n".join(problems[:12]) + (f"\n... and {len(problems) - 12} more" if len(problems) > 12 else "")
        QMessageBox.critical(self, title, box_text)

    def maybe_save(self) -> bool:
        """True if it is fine to throw the current design away (saved, discarded, or unchanged)."""
        if not self.document.is_modified():
            return True
        answer = QMessageBox.question(
            self, "Unsaved changes", f"Save the changes to {self.document.display_name()}?",
            QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel, QMessageBox.Save)
        if answer == QMessageBox.Save:
            return self.save()
        return answer == QMessageBox.Discard

    def _scene_name(self) -> str:
        """The open scene's file name, for a message about a fog that cannot be fitted to it."""
        return Path(self.view.scene_path).name or "the scene"

    def new(self) -> None:
        """File > New: the starter design, fitted to the open scene."""
        try:
            design = starter_design(self.view.scene)
        except DesignError as error:
            self.show_error("Cannot make a new design", f"{self._scene_name()}: {error}")
            return
        if self.maybe_save():
            self._remember_scene()
            self.document.reset(design, "")
            self._starter = (design, None)
            self.statusBar().showMessage(f"New design: a light haze and some ground fog, {self._fitted_to()}", 6000)

    def _fitted_to(self) -> str:
        """What File > New and New from Preset fitted their design to, for the status bar."""
        return "fitted to the scene" if self.view.scene is not None else "at the bundled countryside's size"

    def _showing_untouched_starter(self) -> bool:
        """The starter design or a preset's as made (the window's first, File > New's or New from
        Preset's), unsaved and unedited (or edited and undone back to it): nothing of the user's would
        be lost in making another."""
        document = self.document
        return document.design is self._starter[0] and not document.path and not document.is_modified()

    def _starter_for_scene(self) -> str:
        """The untouched starter or preset design made again for the scene just opened (a fresh
        document, as File > New or New from Preset would make it there: no undo step, the stack clean);
        returns the status bar's words for it."""
        preset = self._starter[1]
        what = "the starter design" if preset is None else f"the preset {preset}"
        try:
            design = starter_design(self.view.scene, preset)
        except DesignError as error:   # a scene so large (1e12 units) the fog leaves the format's bounds
            return f"; {what} kept, it cannot be fitted to the scene ({error})"
        self.document.reset(design, "")
        self._starter = (design, preset)
        return f", {what} fitted to it"

    def new_from_preset(self, name: str | None = None) -> bool:
        """A new design from preset ``name`` (None: chosen in the gallery), fitted to the open scene."""
        scene = self.view.scene
        if name is None:
            label = (f"the open scene ({Path(self.view.scene_path).name or 'unsaved'})" if scene is not None
                     else "the bundled countryside's size (no scene is open)")
            gallery = PresetGallery(label, self)
            if gallery.exec() != QDialog.Accepted or gallery.chosen() is None:
                return False
            name = gallery.chosen()
        try:
            design = starter_design(scene, name)
        except DesignError as error:  # a scene so large (1e12 units) the fog leaves the format's bounds
            self.show_error("Cannot make a design from the preset", f"{self._scene_name()}: {error}")
            return False
        if not self.maybe_save():
            return False
        self._remember_scene()
        self.document.reset(design, "")
        self._starter = (design, name)
        self.statusBar().showMessage(f"New design from the preset {name}, {self._fitted_to()}", 6000)
        return True

    def fit_to_scene(self) -> None:
        """Design > Fit to scene (one undo step, none when it already fits; see :mod:`app.scene_fit`)."""
        self.statusBar().showMessage(fit_to_open_scene(self.document, self.view), 8000)

    def open_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Open fog design", self._folder(), DESIGN_FILTER)
        if path:
            self.open_design(path)

    def open_design(self, path, with_scene: bool = True) -> bool:
        """Open the design file ``path``; ``with_scene``: over the scene it was last opened or saved
        with (:mod:`app.design_scenes`), when that is not the open one (``fogdesign edit --scene``
        names its own). Over the very scene file it was last seen over, unchanged since (that one,
        or the one ``--scene`` names when it is the same), the view comes back as it was left."""
        if not self.maybe_save():
            return False
        self._remember_scene()    # the view the design leaving the window was seen at
        try:
            self.document.load_file(path)
        except DesignError as error:
            self.show_error("Cannot open the design", other_kind(path, "design") or error)
            return False
        except (OSError, ValueError) as error:
            self.show_error("Cannot open the design", f"{path}: {error}")
            return False
        self._add_recent(path)
        last = design_scenes.recall(settings(), path) if with_scene else None
        view = design_scenes.recall_view(settings(), path)   # before the scene opening writes its own
        message, timeout = f"Opened {path}", 5000
        if last is not None and last[0] != self.view.scene_path and self.open_scene(*last):
            message, timeout = f"{message} over {last[0]}, the scene it was last saved with", 8000
        if self._restore_view(view):
            message, timeout = f"{message}, at the view it was left at", 8000
        self._remember_scene()
        self.statusBar().showMessage(message, timeout)
        return True

    def _remember_scene(self) -> None:
        """The design's file is shown over the open scene, at this view: open them together, at it,
        next time."""
        if self.document.path and self.view.scene is not None and self.view.scene_path:
            design_scenes.remember(settings(), self.document.path, self.view.scene_path,
                                   getattr(self.view.scene, "up", None), self._kept_view())

    def _kept_view(self) -> dict | None:
        """The view as the settings (per design) and the recovery file keep it (None: no scene file)."""
        return design_scenes.kept_view(self.view.camera, self.viewport.shown_camera, self.view.scene_file)

    def _restore_view(self, kept) -> bool:
        """Back to the view ``kept`` (a :meth:`_kept_view` as stored) if it was kept over the open scene's
        file as it is now; False, the view left as it is, for any other scene or a stored value that is
        not a view (NaN, out of range, corrupt)."""
        back = design_scenes.view_over(kept, self.view.scene_file)
        return back is not None and self.viewport.restore_view(*back)

    def open_scene_dialog(self) -> None:
        """File > Open Scene: a scene JSON or a mesh, and its up axis (the last one chosen, remembered)."""
        chosen = choose_scene(self, self._folder(), SCENE_FILTER, settings().value("scene_up") or None)
        if chosen:
            path, up = chosen
            settings().setValue("scene_up", up or "")
            self.open_scene(path, up)

    def open_scene(self, path, up: str | None = None) -> bool:
        """Show the scene or mesh file ``path`` (``up``: its mesh's up axis, see fogcore.load_scene).
        Over the untouched starter design, or a preset's, it is made again for the scene (as File > New
        or New from Preset there would); any other design is kept as it is (Design > Fit to Scene fits it)."""
        try:
            scene = load_scene(path, up)
        except ImportError as error:
            self.show_error("Cannot open the scene", f"scenes are not supported yet ({error})")
            return False
        except OSError as error:   # the loader names a missing file or a folder itself; not one it cannot read
            self.show_error("Cannot open the scene", f"{error.filename or path}: cannot be read "
                                                     f"({error.strerror or error}); check the path and permissions")
            return False
        except (ValueError, KeyError, TypeError) as error:
            message = str(error)
            if getattr(error, "problems", None):
                message = error
            elif str(path) not in message:  # the scene loader's own messages name the file already
                message = f"{path}: {message}"
            message = other_kind(path, "scene") or message
            self.show_error("Cannot open the scene", message)
            return False
        starter = self._showing_untouched_starter()
        self.view.set_scene(scene, str(Path(path).resolve()))
        self._remember_scene()
        turned = ", its z up turned to y up" if up == "z" else ""
        message = f"Scene {path}{turned}" + (self._starter_for_scene() if starter else "")
        if scene.notes:   # a texture or material file the mesh names is not there: say why it is grey
            more = f" (and {len(scene.notes) - 1} more missing)" if len(scene.notes) > 1 else ""
            message += f". Note: {scene.notes[0]}{more}"
        if scene.up_hint:   # an STL or PLY read y up unasked: a CAD model lies on its side
            message += f". {scene.up_hint}: if the model lies on its side, open it again with Up axis Z up (--up z)"
        self.statusBar().showMessage(message, 20000 if scene.notes or scene.up_hint else 5000)
        return True

    def save(self) -> bool:
        if not self.document.path:
            return self.save_as()
        return self._save_to(None)

    def _save_to(self, path) -> bool:
        """Save to ``path`` (None: the document's own); errors go to a dialog and nothing is written.
        The document's own file, changed on disk since it was opened or saved here, is replaced only if
        the user says so (another program's or editor's work is in it)."""
        target = str(Path(path).resolve()) if path else self.document.path
        if target == self.document.path and self.document.changed_on_disk() and QMessageBox.question(
                self, "File changed on disk",
                f"{target} was changed on disk (by another program or editor window) since it was opened or "
                "saved here. Replace it with this design? (No: nothing is written; File > Save As keeps both)",
                QMessageBox.Yes | QMessageBox.No, QMessageBox.No) != QMessageBox.Yes:
            return False
        try:
            self.document.save(target)
        except DesignError as error:  # a design the loader would refuse is never written
            self.show_error("Cannot save", str(error))
            return False
        except OSError as error:
            self.show_error("Cannot save", f"{target}: {_reason(error)}; {_save_fix(error, target)}. The file "
                                           "there is as it was and the design is still open, unsaved")
            return False
        self._remember_scene()
        self.statusBar().showMessage(f"Saved {target}", 5000)
        return True

    def save_as(self) -> bool:
        """File > Save As: ".json" added to a name typed without a suffix; a file there that is not a fog
        design (a scene, an image) is replaced only if the user says so a second time."""
        path, _ = QFileDialog.getSaveFileName(self, "Save fog design as", self._folder(), DESIGN_FILTER)
        path = self._with_suffix(path, ".json", Path(path).suffix == "") if path else ""
        if not path or not self._replace_other_kind(path) or not self._save_to(path):
            return False
        self._add_recent(path)
        return True

    def _replace_other_kind(self, path: str) -> bool:
        """True unless ``path`` is a file other than a fog design and the user will not replace it."""
        if not Path(path).is_file():
            return True
        data = json_object(path)
        if data is not None and is_design(data):
            return True
        what = "a scene" if other_kind(path, "design") else "not a fog design"
        return QMessageBox.question(
            self, "Replace a file that is not a design?",
            f"{path} is {what}. Replace it with this fog design? (No: choose another name)",
            QMessageBox.Yes | QMessageBox.No, QMessageBox.No) == QMessageBox.Yes

    def _with_suffix(self, path: str, suffix: str, add: bool) -> str:
        """``path`` from a save dialog, ``suffix`` added when ``add``; "" when that makes the name of a
        file that exists and the user will not replace it (the dialog asked about the name as typed, and
        "view" typed over an earlier view.png replaced it without a word)."""
        if not add:
            return path
        path += suffix
        if Path(path).exists() and QMessageBox.question(
                self, "Replace file?", f"{path} already exists. Replace it?",
                QMessageBox.Yes | QMessageBox.No, QMessageBox.No) != QMessageBox.Yes:
            return ""
        return path

    def revert(self) -> None:
        if not self.document.path:
            return
        if self.document.is_modified():
            answer = QMessageBox.question(self, "Revert", f"Throw away the changes to {self.document.display_name()}?",
                                          QMessageBox.Yes | QMessageBox.No, QMessageBox.No)
            if answer != QMessageBox.Yes:
                return
        try:
            self.document.revert()
        except DesignError as error:
            self.show_error("Cannot revert", error)
        except OSError as error:
            self.show_error("Cannot revert", f"{self.document.path}: {error}")

    def export_image(self) -> None:
        """The viewport's view at full quality without the gizmos (an artist's render, not the editing
        view), as a PNG written whole or not at all."""
        path, _ = QFileDialog.getSaveFileName(self, "Export viewport image", self._folder(), "PNG images (*.png)")
        path = self._with_suffix(path, ".png", not path.lower().endswith(".png")) if path else ""
        if path:
            try:
                write_png(path, np.ascontiguousarray(self.viewport.clean_frame()[..., :3]))
            except OSError as error:
                self.show_error("Cannot export", f"{path}: could not write the image ({error.strerror or error})")

    def recover(self, session_path) -> bool:
        """Open a crashed session's autosave: the file it came from, then the unsaved changes on top (one
        undo step), over the scene it was shown on, at the view and the time it was at (the view only over
        that scene file unchanged since); autosaved again at once, under this editor's name. A file that
        is gone or no longer a design it can read leaves the work untitled, and the status bar says so
        (Save asks where)."""
        try:
            session = read_session(session_path)
        except RecoveryError as error:
            self.show_error("Cannot recover", error)
            return False
        base, original, lost = FogDesign(), session.path, ""
        if original:
            try:
                base = fogcore.load(original)
            except (DesignError, OSError) as error:
                lost, original = f"; its file {original} cannot be opened now ({_reason(error)}): Save asks where", ""
        self._remember_scene()
        self.document.reset(base, original)
        self.document.apply(session.design, "Recover unsaved changes")
        if session.scene and self.view.scene is None and Path(session.scene).exists():
            self.open_scene(session.scene, session.scene_up)
        self._restore_view(session.view)
        self.view.set_time(session.t)
        self.autosaver.write()
        self.statusBar().showMessage(f"Recovered the unsaved work on {self.document.display_name()}{lost}", 20000)
        return True

    def _folder(self) -> str:
        return str(Path(self.document.path).parent) if self.document.path else str(Path.cwd())

    def _recent(self) -> list[str]:
        value = settings().value("recent", [])
        if isinstance(value, str):
            value = [value]
        return [v for v in (value or []) if v]

    def _add_recent(self, path) -> None:
        path = str(Path(path).resolve())
        recent = [path] + [p for p in self._recent() if p != path]
        settings().setValue("recent", recent[:MAX_RECENT])

    def _fill_recent(self) -> None:
        """The menu of recent files that still exist (a deleted or moved one leaves the list)."""
        self.recent_menu.clear()
        stored = self._recent()
        recent = [p for p in stored if Path(p).is_file()]
        if recent != stored:
            settings().setValue("recent", recent)
        for path in recent:
            a = self.recent_menu.addAction(menu_text(path))
            a.triggered.connect(lambda _=False, p=path: self.open_design(p))
        if not recent:
            a = self.recent_menu.addAction("(none)")
            a.setEnabled(False)

    # --- window events ------------------------------------------------------------

    def dragEnterEvent(self, event):  # noqa: N802
        if event.mimeData().hasUrls() and any(u.isLocalFile() for u in event.mimeData().urls()):
            event.acceptProposedAction()

    def dropEvent(self, event):  # noqa: N802
        for url in event.mimeData().urls():
            if url.isLocalFile():
                self.open_dropped(url.toLocalFile())
        event.acceptProposedAction()

    def open_dropped(self, path) -> bool:
        """A dropped file: a fog design if it says so, a scene JSON or a mesh (glTF, OBJ, STL...)
        as the scene; a .json file that cannot be read goes to the design's error message."""
        data = json_object(path)
        if data is not None:
            return self.open_design(path) if is_design(data) else self.open_scene(path)
        if str(path).lower().endswith(".json"):
            return self.open_design(path)
        return self.open_scene(path)  # a mesh: never the unsaved-changes prompt for it

    def closeEvent(self, event):  # noqa: N802
        if self.animation.stop_recording_for_close() and self.maybe_save():
            self.autosaver.discard()
            self._remember_scene()
            self._save_layout()
            event.accept()
        else:
            event.ignore()


# the keys (key, modifiers) a slider, drop-down list or list moves by, which are the window's shortcuts elsewhere
_END_KEYS = {(Qt.Key_Home, Qt.NoModifier), (Qt.Key_End, Qt.NoModifier)}
# those a slider alone moves by (a step): a list or drop-down list ignores them, so they stay the window's there
_STEP_KEYS = {(Qt.Key_Left, Qt.AltModifier), (Qt.Key_Right, Qt.AltModifier)}


class Dock(QDockWidget):
    """A dock whose widgets' status tips (their hover text, a dragged key's time) reach the main window's
    status line when it floats too: Qt hands a status tip up the parents only to the first window, the
    floating dock itself, so a floating timeline said nothing there."""

    def event(self, event):
        if event.type() == QEvent.StatusTip and self.isWindow():
            return QApplication.sendEvent(self.parentWidget(), event)
        return super().event(event)


class PanelKeys(QObject):
    """The window's keys where the focus is in a panel (an app-wide event filter on ShortcutOverride).

    Ctrl+Z and Ctrl+Shift+Z typed in a text or number box of ``window`` undo and redo the design:
    a line edit or spin box takes these keys for its own text (ShortcutOverride), so after typing a
    weight and Enter, Ctrl+Z did nothing, and in a name box it put the old text back while the design
    kept the new name. The boxes commit on Enter or leaving them, so the design's stack is what the
    keys mean there too.

    Tab moves the focus to the next box or control, as in any form; only the viewport takes it for
    fly mode (View > Fly Mode's shortcut): typed in a position's x box, Tab turned fly mode on and
    left the focus there instead of going to y.

    Space on a focused checkbox (a group box's too), button or drop-down list ticks, presses or opens
    it, as everywhere in Qt: Animation > Play / Pause took it, so tabbing to "loop" and pressing Space started playing
    and left the box as it was. Elsewhere (the viewport, the timeline, the term list) Space plays.

    Home and End on a focused slider, drop-down list or list (the term list) move it to its ends (its
    first or last row), as in any form, Alt+Left and Alt+Right a slider a step, and F on a list or
    drop-down list picks the next item starting with F: Go to Start / End, Previous / Next Key and
    View > Frame Scene took them, so Home on a slider moved the time to 0 and left the slider where it
    was. Alt+Left and Alt+Right stay Previous / Next Key on a list or drop-down list (which does nothing
    with them), and all of them in the viewport and the timeline's key strip.

    A floating dock's widgets count as the window's: its shortcuts act there too (a floating dock is
    a tool window of it)."""

    def __init__(self, window):
        super().__init__(window)
        self.window = window
        QApplication.instance().installEventFilter(self)   # the boxes are the focus, not the window

    def eventFilter(self, obj, event):  # noqa: N802 - Qt's name
        if event.type() != QEvent.ShortcutOverride or not isinstance(obj, QWidget):
            return False
        if not self._in_window(obj):
            return False
        if isinstance(obj, (QLineEdit, QAbstractSpinBox)) and (event.matches(QKeySequence.Undo)
                                                                or event.matches(QKeySequence.Redo)):
            return True     # left unaccepted: the window's Undo / Redo shortcut takes the key
        if obj is not QApplication.focusWidget():
            return False
        key = (event.key(), event.modifiers() & ~Qt.KeypadModifier)
        if (key == (Qt.Key_Tab, Qt.NoModifier) and obj is not self.window.viewport
                or key == (Qt.Key_Space, Qt.NoModifier) and isinstance(obj, (QAbstractButton, QComboBox, QGroupBox))
                or key in _END_KEYS and isinstance(obj, (QAbstractSlider, QComboBox, QAbstractItemView))
                or key in _STEP_KEYS and isinstance(obj, QAbstractSlider)
                or key == (Qt.Key_F, Qt.NoModifier) and isinstance(obj, (QComboBox, QAbstractItemView))):
            event.accept()  # the widget's own key: Qt moves the focus on, ticks, presses or moves the widget
            return True
        return False

    def _in_window(self, widget) -> bool:
        """``widget`` is in the window, or in one of its docks floating as a window of its own."""
        top = widget.window()
        return top is self.window or isinstance(top, QDockWidget) and top.parentWidget() is self.window


def _reason(error) -> str:
    """An OSError's words (``No space left on device``), or a DesignError's line."""
    return (getattr(error, "strerror", None) or str(error)) if isinstance(error, OSError) else str(error)


def _save_fix(error: OSError, target: str) -> str:
    """What to do about a save that failed with ``error`` (an OSError) at ``target``."""
    code = error.errno
    if code in (errno.ENOSPC, errno.EDQUOT):
        return "free some space on that disk, or save elsewhere with File > Save As"
    if code in (errno.EACCES, errno.EPERM, errno.EROFS):
        return "the folder or the file is read-only: save elsewhere with File > Save As, or make it writable"
    if code == errno.EISDIR:
        return "a folder has that name: save under another name with File > Save As"
    if code in (errno.ENOENT, errno.ENOTDIR):
        return f"the folder {Path(target).parent} is not there: save elsewhere with File > Save As"
    return "save elsewhere with File > Save As"


def _scroll(widget):
    """``widget`` in a vertical scroll area without a tab stop of its own (Tab went from the term list's
    buttons to the area, showing no focus, and only then to the Fog settings' first box)."""
    area = QScrollArea()
    area.setFocusPolicy(Qt.NoFocus)
    area.setWidgetResizable(True)
    area.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
    area.setWidget(widget)
    area.setMinimumWidth(widget.minimumSizeHint().width() + area.verticalScrollBar().sizeHint().width() + 4)
    area.setFrameShape(QScrollArea.NoFrame)
    return area


def install_excepthook(parent=None) -> None:
    """Show uncaught exceptions in a dialog (and on stderr) instead of aborting the editor."""
    showing = []

    def hook(kind, value, tb):
        text = "".join(traceback.format_exception(kind, value, tb))
        sys.stderr.write(text)
        if showing or issubclass(kind, KeyboardInterrupt):
            return
        showing.append(True)
        try:
            box = QMessageBox(QMessageBox.Critical, "Unexpected error",
                              f"{kind.__name__}: {value}\n\nThe editor keeps running; save your work.", parent=parent)
            box.setDetailedText(text)
            box.exec()
        finally:
            showing.clear()

    sys.excepthook = hook


def schedule(delay_ms, fn):
    QTimer.singleShot(delay_ms, fn)
