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
