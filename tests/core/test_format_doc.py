"""docs/format.md's field tables are the field descriptions, written out (fogcore.format_doc)."""
from pathlib import Path

from fogcore import format_doc
from fogcore.families import COMMON_FIELDS, FAMILIES

DOC = Path(__file__).resolve().parents[2] / "docs" / "format.md"


def test_the_generated_tables_are_current():
    text = DOC.read_text("utf-8")
    assert format_doc.blocks(text) == format_doc.tables(), \
        "regenerate them: python -m fogcore.format_doc docs/format.md"
    assert format_doc.rewrite(text) == text


def test_every_family_and_field_has_a_row():
    rows = format_doc.tables()["term-fields"].splitlines()
    for f in COMMON_FIELDS:
        assert any(row.startswith(f"| every term | `{f.name}` |") for row in rows)
    for kind, record in FAMILIES.items():
        assert f"| `{kind}` |" in format_doc.tables()["families"]
        for f in record.fields:
            row = next(r for r in rows if r.startswith(f"| `{kind}` | `{f.name}` |"))
            assert f.meaning in row and (f.bounds_text() in row)


def test_the_command_rewrites_a_stale_copy(tmp_path):
    stale = tmp_path / "format.md"
    text = DOC.read_text("utf-8")
    stale.write_text(text.replace("| `sigma` |", "| `sigma_old` |"), "utf-8")
    assert format_doc.main([str(stale)]) == 0
    assert stale.read_text("utf-8") == text
    assert [p.name for p in tmp_path.iterdir()] == ["format.md"], "no temporary left beside it"


def test_a_bad_path_is_one_line_and_changes_nothing(tmp_path, capsys):
    """It raised FileNotFoundError with a traceback; a file without tables (a typo, '--help') was
    rewritten as it was, without a word."""
    assert format_doc.main([str(tmp_path / "missing.md")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing.md: No such file or directory" in err
    plain = tmp_path / "notes.md"
    plain.write_text("# notes\n", "utf-8")
    assert format_doc.main([str(plain)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "notes.md: holds no" in err
    assert plain.read_text("utf-8") == "# notes\n"
