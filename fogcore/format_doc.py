"""The field tables of ``docs/format.md``, written from the field descriptions.

``docs/format.md`` holds each table between ``<!-- generated: NAME -->`` and
``<!-- end generated -->``; a test checks that they equal :func:`tables`, and

    python -m fogcore.format_doc docs/format.md

rewrites them after a description changes. The prose around them is written by hand.
"""
from __future__ import annotations

import json
import re
import sys
from dataclasses import replace
from pathlib import Path

from .atomic import write_whole
from .families import COMMON_FIELDS, FAMILIES, Field
from .format_fields import MAX_DEGREE, MAX_FILE_BYTES, MAX_KEYS, MAX_NAME, MAX_TERMS, TOP

_BLOCK = re.compile(r"(<!-- generated: (?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- end generated -->)", re.S)


def _value_text(f: Field) -> str:
    """What the field holds, with its bounds, e.g. 'number > 0 or null'."""
    bounds = f.bounds_text()
    if f.kind == "number":
        text = f"number {bounds}".strip()
    elif f.kind == "bool":
        text = "true or false"
    elif f.kind == "string":
        text = " or ".join(f'`"{c}"`' for c in f.choices) if f.choices else "string"
    elif f.kind == "vec3":
        text = "`[x, y, z]`" + (f", each {bounds}" if bounds else "")
    elif f.kind == "direction":
        text = "`[x, y, z]`, not zero"
    elif f.kind == "axes":
        text = "list of 1 to 3 directions"
    elif f.kind == "per_axis":
        text = f"number {bounds}, or a list of one per axis".replace("number ,", "number,")
    elif f.kind == "control":
        text = (f"numbers{' ' + bounds if bounds else ''} nested one level per axis, 1 to {MAX_DEGREE + 1} a level, "
                "not ragged")
    elif f.kind == "const":
        text = f"`{json.dumps(f.choices[0])}`"
    elif f.kind == "object":
        text = f"object (see {f.part.name.capitalize()})"
    elif f.kind == "terms":
        text = f"list of at most {f.max_items} terms"
    elif f.kind == "list":
        size = f"at least {f.min_items} " if f.min_items else (f"at most {f.max_items} " if f.max_items else "")
        text = f"list of {size}{f.part.name}s"
    else:  # value
        text = "number or nested lists of numbers"
    return text + (" or null" if f.nullable else "")


def _default_text(f: Field) -> str:
    if f.required:
        return "required"
    if f.default == {}:
        return "calm" if f.name == "wind" else "`{}`"
    value = list(f.default) if isinstance(f.default, tuple) else f.default
    return f"`{json.dumps(value)}`"


def _row(cells) -> str:
    return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"


def _field_table(fields, first=()) -> list[str]:
    out = [_row(["field", *[h for h, _ in first], "value", "unit", "default", "meaning"]),
           "|" + "---|" * (5 + len(first))]
    for f in fields:
        out.append(_row([f"`{f.name}`", *[fn(f) for _, fn in first], _value_text(f), f.unit or "",
                         _default_text(f), f.meaning]))
    return out


def tables() -> dict[str, str]:
    """``{block name: markdown}`` of every generated table."""
    families = [_row(["type", "rho(x)"]), "|---|---|"]
    families += [_row([f"`{kind}`", f"`{record.formula}`"]) for kind, record in FAMILIES.items()]
    term_fields = [_row(["type", "field", "value", "unit", "default", "meaning"]), "|---|---|---|---|---|---|"]
    for f in COMMON_FIELDS:
        term_fields.append(_row(["every term", f"`{f.name}`", _value_text(f), f.unit or "", _default_text(f),
                                 f.meaning]))
    for kind, record in FAMILIES.items():
        for f in record.fields:
            term_fields.append(_row([f"`{kind}`", f"`{f.name}`", _value_text(f), f.unit or "", _default_text(f),
                                     f.meaning]))
    limits = [f"Files up to {MAX_FILE_BYTES // 2 ** 20} MiB, up to {MAX_TERMS} terms, polynomial degree up to "
              f"{MAX_DEGREE} per axis ({MAX_DEGREE + 1} control values), up to {MAX_KEYS:,} keys in the wind and "
              f"in all tracks together, strings up to {MAX_NAME:,} characters. Larger is refused with a message "
              "that names the limit."]
    out = {"top-level": _field_table(TOP.fields), "families": families, "term-fields": term_fields,
           "limits": limits}
    for field in TOP.fields:
        if field.kind == "object":
            out[field.name] = _field_table(_section_fields(field.part))
    return {name: "\n".join(lines) + "\n" for name, lines in out.items()}


def _section_fields(section):
    """A section's fields, then those of the lists it holds (a wind's keys, an animation's tracks and their keys)."""
    fields = list(section.fields)
    for f in section.fields:
        if f.kind == "list":
            fields += [replace(g, name=f"{f.name}[].{g.name}") for g in _section_fields(f.part)]
    return fields


def rewrite(text: str) -> str:
    """``text`` with every generated block replaced by the current table."""
    current = tables()

    return _BLOCK.sub(lambda m: m.group(1) + current[m.group("name")] + m.group(4), text)


def blocks(text: str) -> dict[str, str]:
    """``{name: body}`` of the generated blocks in ``text``."""
    return {m.group("name"): m.group("body") for m in _BLOCK.finditer(text)}


def main(argv: list[str]) -> int:
    """Rewrite the generated tables of each file named in ``argv``; 0, or 1 with one line on stderr
    for a file that cannot be read or written or holds no generated table (it is left as it was)."""
    if not argv:
        print("usage: python -m fogcore.format_doc docs/format.md", file=sys.stderr)
        return 2
    for name in argv:
        path = Path(name)
        try:
            text = path.read_text("utf-8")
            if not blocks(text):
                print(f"format_doc: {name}: holds no '<!-- generated: NAME -->' table; give docs/format.md",
                      file=sys.stderr)
                return 1
            new = rewrite(text).encode("utf-8")
            write_whole(path, lambda stream: stream.write(new))
        except (OSError, UnicodeDecodeError) as error:
            print(f"format_doc: {name}: {getattr(error, 'strerror', None) or error}; give docs/format.md",
                  file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
