"""The document and its undo commands: every kind of edit undoes and redoes exactly."""
from __future__ import annotations

import dataclasses

import fogcore
from fogcore import Cosine, Point

from app.document import Document


def test_undo_back_to_start_restores_the_file(document, sample_design):
    original = fogcore.dumps(sample_design)
    document.edit_term(0, weight=0.01)
    document.set_fields("colour", fog_color=(1.0, 0.0, 0.0))
    document.add_term(Point(weight=1.0, center=(1, 2, 3)))
    document.remove_term(1)
    document.duplicate_term(0)
    document.move_term(0, 2)
    document.edit_term(0, enabled=False)
    document.edit_term(0, name="renamed")
    assert document.is_modified()
    assert document.undo_stack.count() == 8
    while document.undo_stack.canUndo():
        document.undo_stack.undo()
    assert fogcore.dumps(document.design) == original
    assert not document.is_modified()
    while document.undo_stack.canRedo():
        document.undo_stack.redo()
    assert document.design.terms[0].name == "renamed"


def test_each_edit_undoes_and_redoes(document):
    edits = [
        lambda: document.edit_term(2, weight=0.5),
        lambda: document.edit_term(2, wind=0.0),
        lambda: document.edit_term(2, enabled=False),
        lambda: document.edit_term(2, name="waves"),
        lambda: document.edit_term(4, center=(0.0, 1.0, 2.0)),
        lambda: document.set_fields("max", max_distance=50.0),
        lambda: document.set_fields("sky", sky_distance=300.0),
        lambda: document.add_term(Cosine(weight=1.0), 0),
        lambda: document.remove_term(0),
        lambda: document.duplicate_term(3),
        lambda: document.move_term(1, 3),
    ]
    for edit in edits:
        before = document.design
        edit()
        after = document.design
        assert after != before
        document.undo_stack.undo()
        assert document.design == before
        document.undo_stack.redo()
        assert document.design == after


def test_continuous_edits_merge_into_one_step(document):
    for v in (0.1, 0.2, 0.3, 0.4):
        document.edit_term(0, merge=(0, "weight"), weight=v)
    document.end_merge()
    assert document.undo_stack.count() == 1
    document.edit_term(0, merge=(0, "weight"), weight=0.9)  # a new drag: a new step
    assert document.undo_stack.count() == 2
    document.undo_stack.undo()
    assert document.design.terms[0].weight == 0.4
    document.undo_stack.undo()
    assert document.design.terms[0].weight == 0.004


def test_signals_and_selection(qtbot, document):
    seen = []
    document.changed.connect(seen.append)
    document.select(2)
    with qtbot.waitSignal(document.selection_changed):
        document.add_term(Point(weight=1.0))
    assert document.selected == len(document.design.terms) - 1
    document.undo_stack.undo()
    assert document.selected == 2  # the term the user had selected, not the clamp's last one
    assert len(seen) == 2


def test_undo_and_redo_restore_the_selection_of_each_step(document):
    document.select(1)
    document.remove_term(1)          # selects what took its place
    document.select(3)
    document.duplicate_term(3)       # selects the copy, 4
    assert document.selected == 4
    document.undo_stack.undo()
    assert document.selected == 3
    document.undo_stack.undo()
    assert document.selected == 1 and document.design.terms[1].type == "height"
    document.undo_stack.redo()
    assert document.selected == 1 and document.design.terms[1].type == "cosine"
    document.undo_stack.redo()
    assert document.selected == 4


def test_redo_of_a_merged_drag_gives_its_last_value(document):
    for v in (0.1, 0.2, 0.3, 0.4):
        document.edit_term(0, merge=(0, "weight"), weight=v)
    document.end_merge()
    document.undo_stack.undo()
    assert document.design.terms[0].weight == 0.004
    document.undo_stack.redo()
    assert document.design.terms[0].weight == 0.4
    assert document.undo_stack.count() == 1


def test_no_op_edits_push_nothing(document):
    document.edit_term(0, weight=document.design.terms[0].weight)
    assert document.undo_stack.count() == 0


def test_save_marks_clean_and_writes_canonical_text(tmp_path, document):
    document.edit_term(0, weight=0.25)
    path = tmp_path / "out.json"
    document.save(path)
    assert not document.is_modified()
    assert fogcore.load(path) == document.design
    assert path.read_text() == fogcore.dumps(document.design)


def test_revert_reads_the_file(sample_path, sample_design):
    doc = Document()
    doc.load_file(sample_path)
    doc.edit_term(0, weight=9.0)
    doc.revert()
    assert doc.design == sample_design
    assert not doc.is_modified()
    assert dataclasses.replace(doc.design) == sample_design
