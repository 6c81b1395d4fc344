"""The view state apart from the document, and panels that listen to the fields they show."""
from __future__ import annotations

import pytest

from fogcore.render import RenderSettings

from app.global_panel import GlobalPanel
from app.inspector import InspectorPanel
from app.term_list import TermListPanel
from app.view_state import ViewState


def test_each_field_has_its_signal_emitted_only_on_a_real_change(qtbot):
    view = ViewState()
    seen = []
    for name in ("settings_changed", "progressive_changed", "time_changed", "scene_changed"):
        getattr(view, name).connect(lambda value, n=name: seen.append((n, value)))
    assert view.settings == RenderSettings() and view.t == 0.0 and view.progressive and view.scene is None
    view.set_render(view="transmittance")
    view.set_render(view="transmittance")  # the same: no signal
    view.set_time(2.5)
    view.set_time(2.5)
    view.set_progressive(False)
    assert seen == [("settings_changed", RenderSettings(view="transmittance")), ("time_changed", 2.5),
                    ("progressive_changed", False)]
    with pytest.raises(ValueError, match="view"):
        view.set_render(view="sideways")   # validated by RenderSettings itself
    assert view.settings.view == "transmittance"


def test_the_document_holds_no_view():
    from app.document import Document

    doc = Document()
    for name in ("view", "set_view", "view_changed", "scene", "set_scene", "place_requested"):
        assert not hasattr(doc, name), name


def test_the_viewport_renders_at_the_view_states_time(qtbot, window):
    window.resize(800, 600)
    with qtbot.waitExposed(window):
        window.show()
    vp = window.viewport
    calls = []

    class Spy:
        def __init__(self, painter):
            self.painter = painter

        def __getattr__(self, name):
            return getattr(self.painter, name)

        def paint(self, *args, **kwargs):
            calls.append(args[7])  # t
            return self.painter.paint(*args, **kwargs)
    qtbot.waitUntil(lambda: vp.painter is not None and vp.frames > 0, timeout=10000)
    vp._gl.painter = Spy(vp._gl.painter)
    frames = vp.frames
    window.view.set_time(12.5)
    qtbot.waitUntil(lambda: vp.frames > frames, timeout=5000)
    assert calls[-1] == 12.5
    vp._gl.painter = vp._gl.painter.painter


def test_the_document_names_the_fields_that_changed(qtbot, document):
    seen = []
    document.fields_changed.connect(seen.append)
    document.set_fields("colour", fog_color=(1.0, 0.0, 0.0))
    document.edit_term(0, weight=0.5)
    document.undo_stack.undo()
    assert seen == [{"fog_color"}, {"terms"}, {"terms"}]


def test_panels_redraw_only_for_the_fields_they_show(qtbot, document, view, monkeypatch):
    panels = {"global": GlobalPanel(document, view), "terms": TermListPanel(document, view),
              "inspector": InspectorPanel(document, view)}
    calls = {name: 0 for name in panels}
    for name, panel in panels.items():
        qtbot.addWidget(panel)
        method = "refresh" if name == "inspector" else "_on_design_change"
        original = getattr(panel, method)

        def counting(*args, _name=name, _original=original):
            calls[_name] += 1
            return _original(*args)
        monkeypatch.setattr(panel, method, counting)
    document.set_fields("colour", fog_color=(1.0, 0.0, 0.0))
    assert calls == {"global": 1, "terms": 0, "inspector": 0}
    document.edit_term(0, weight=0.5)
    assert calls == {"global": 1, "terms": 1, "inspector": 1}
    document.set_fields("both", max_distance=50.0, terms=document.design.terms[:2])
    assert calls == {"global": 2, "terms": 2, "inspector": 2}
    assert panels["terms"].list.count() == 2 and panels["global"].max_distance.value() == 50.0
