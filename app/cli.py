"""``fogdesign edit [DESIGN] [--scene SCENE]`` and ``fogdesign bench-editor`` (registered into fogcore.cli)."""
from __future__ import annotations

import sys
import time
from pathlib import Path

from fogcore.scene_flags import add_scene_flags, check_up, scene_of

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_DESIGN = ROOT / "scenes" / "fig8-point-potentials.json"  # the paper's figure 8
DEFAULT_SCENE = ROOT / "scenes" / "countryside.json"


def register(subparsers) -> None:
    p = subparsers.add_parser("edit", help="open the fog editor (default: the paper's figure 8 on the countryside)",
                              description="Open the fog editor on DESIGN over SCENE (with neither: the paper's "
                                          "figure 8 on the bundled countryside). Needs a display with OpenGL 3.3.")
    p.add_argument("design", nargs="?", metavar="DESIGN",
                   help="fog design file to open (without --scene, a mesh or scene JSON here opens as the scene)")
    add_scene_flags(p, required=False, help="scene JSON or mesh file to show the fog on")
    p.set_defaults(run=_cmd_edit)
    b = subparsers.add_parser("bench-editor", help="time from a slider change to the new frame in the editor, "
                                                   "then frames per second playing figure 10",
                              description="Sweep the first term's weight slider of DESIGN in an editor window and "
                                          "print the time from each change to the frame on screen (full quality "
                                          "and with previews), then play figure 10 and print frames per second. "
                                          "Needs a display (xvfb-run works).")
    b.add_argument("--design", default=str(ROOT / "scenes" / "mix16.json"), metavar="DESIGN",
                   help="the design whose first term's weight slider is swept (default scenes/mix16.json)")
    add_scene_flags(b, required=False, help="scene JSON or mesh file (default scenes/countryside.json)")
    b.add_argument("--size", default="1280x720", metavar="WxH", help="viewport size (default 1280x720)")
    b.add_argument("--steps", default="60", metavar="N", help="slider steps per sweep (default 60)")
    b.set_defaults(run=_cmd_bench)


def _cmd_edit(args) -> int:
    check_up(args)
    design = args.design
    scene = args.scene
    if design is None and scene is None:
        design = str(DEFAULT_DESIGN) if DEFAULT_DESIGN.exists() else None
        scene = str(DEFAULT_SCENE) if DEFAULT_SCENE.exists() else None
    return run_editor(design, scene, up=args.up)


def run_editor(design=None, scene=None, argv=None, up=None) -> int:
    """``fogdesign edit``: the editor window (see :func:`start_editor`), then Qt's event loop.

    Without Qt for Python, a usable display or OpenGL 3.3 it prints one line saying what is missing
    and what to do instead, and returns 1 (:mod:`app.display_check`).
    """
    from .display_check import WHAT_TO_DO_GL, display_problem, message, opengl_problem

    if missing_qt():
        return 1
    problem = display_problem()
    if problem is not None:
        print(message(problem), file=sys.stderr)
        return 1
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from .viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(argv or sys.argv[:1])
    problem = opengl_problem()
    if problem is not None:
        print(message(problem, WHAT_TO_DO_GL), file=sys.stderr)
        return 1
    start_editor(design, scene, argv, up)
    return app.exec()


def missing_qt(command: str = "fogdesign edit") -> bool:
    """True (after printing the one line of :func:`app.display_check.message`) when PySide6 is not installed."""
    from .display_check import WHAT_TO_DO_QT, message, qt_problem

    problem = qt_problem()
    if problem is not None:
        print(message(problem, WHAT_TO_DO_QT, command), file=sys.stderr)
    return problem is not None


def start_editor(design=None, scene=None, argv=None, up=None):
    """Everything ``fogdesign edit`` does before the event loop; returns the main window.

    Makes the QApplication if there is none, opens ``scene`` (its mesh's up axis ``up``) and ``design``, shows the
    window, then offers the crashed sessions' autosaves (:func:`offer_recovery`). Without ``scene``, a mesh or a
    scene JSON given as ``design`` (``fogdesign edit part.glb``, an artist's first try) opens as the scene, as a
    file dropped on the window does: it was refused with "is a scene, not a fog design" over an empty view.
    """
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from .mainwindow import MainWindow, install_excepthook
    from .viewport import default_format

    QSurfaceFormat.setDefaultFormat(default_format())
    app = QApplication.instance() or QApplication(argv or sys.argv[:1])
    app.setApplicationName("fogdesign")
    app.setOrganizationName("fogdesign")
    window = MainWindow()
    install_excepthook(window)
    if scene:
        window.open_scene(scene, up)      # over the window's first design, the starter: fitted to the scene
    if design and scene:
        window.open_design(design, with_scene=False)         # --scene: that one, not the design's last
    elif design:
        window.open_dropped(design)     # a design (over the scene it was last saved with), or a scene
    window.show()
    offer_recovery(window)
    return window


def offer_recovery(window) -> None:
    """Offer the crashed sessions' autosaves (:func:`app.recovery.orphaned_sessions`), newest first, until
    one is recovered into ``window``. A declined one is removed; one left over is kept, for the next
    start (never removed unoffered: two editors that crashed together both left work). A file that
    cannot be read is one line on stderr and the status bar, never a prompt: a corrupt one is removed, a
    newer format's is kept for that fogdesign."""
    from PySide6.QtWidgets import QMessageBox

    from .recovery import RecoveryError, orphaned_sessions, read_session, remove

    sessions = orphaned_sessions()
    for index, session in enumerate(sessions):
        try:
            found = read_session(session)
        except RecoveryError as error:
            line = f"fogdesign: cannot recover {error}; " + ("kept for the newer fogdesign to recover"
                                                             if error.newer else "removed")
            print(line, file=sys.stderr)
            window.statusBar().showMessage(line, 20000)
            if not error.newer:
                remove(session)
            continue
        what = Path(found.path).name if found.path else f"the untitled design {found.design.name!r}" \
            if found.design.name else "an untitled design"
        when = time.strftime(" at %H:%M on %d %b", time.localtime(found.saved)) if found.saved else ""
        answer = QMessageBox.question(
            window, "Recover unsaved work?",
            f"fogdesign did not close normally last time. Open the unsaved work on {what} it autosaved{when}? "
            "(No throws it away; Cancel keeps it, to be offered at the next start.)",
            QMessageBox.Yes | QMessageBox.No | QMessageBox.Cancel, QMessageBox.Yes)
        if answer == QMessageBox.Cancel:       # Esc too: a closed prompt throws nothing away
            return
        if answer != QMessageBox.Yes:
            remove(session)
            continue
        if window.recover(session):
            remove(session)
            left = len(sessions) - index - 1
            if left:
                window.statusBar().showMessage(
                    f"Recovered {what}; {left} more autosave{'s' if left > 1 else ''} of crashed editors "
                    "will be offered at the next start (save this work first)", 20000)
            return


def _cmd_bench(args) -> int:
    from fogcore.render import MAX_IMAGE_SIDE, parse_size

    from . import bench_playback
    from .bench_latency import main
    from .display_check import display_problem, message

    from fogcore import io
    from fogcore.errors import UsageError
    from fogcore.scene import SceneError

    # bad flags (exit 2) and files (exit 1) before the display is looked at: a design the window
    # could not open waited for a frame that never came, and a missing scene was skipped
    check_up(args)                  # before the default scene: --up alone would turn the countryside
    args.scene = args.scene or str(DEFAULT_SCENE)
    parse_size(args.size, "--size", MAX_IMAGE_SIDE)
    if not args.steps.isdigit() or int(args.steps) < 1:
        raise UsageError(f"--steps {args.steps!r}: give a whole number of slider steps, at least 1, e.g. 60")
    args.steps = int(args.steps)
    io.load(args.design)
    try:
        scene_of(args)
    except SceneError as error:
        print(f"fogdesign: {error}", file=sys.stderr)
        return 1
    if missing_qt("fogdesign bench-editor"):
        return 1
    problem = display_problem()
    if problem is not None:
        print(message(problem, command="fogdesign bench-editor"), file=sys.stderr)
        return 1

    return main(args) or bench_playback.main()
