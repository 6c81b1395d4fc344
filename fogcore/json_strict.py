"""``json.loads`` that refuses a key given twice in one object (the design and scene files).

The standard library keeps the last of two equal keys without a word, so a design whose term says
``"weight"`` twice loads with one of them ignored. :func:`loads` raises :class:`DuplicateKey` instead,
with the JSON pointer of the object (RFC 6901) and the key, for the caller's one-line error.
Everything else (syntax errors, nesting, huge integers) is the standard library's, raised as it
raises it.

:func:`parse` is what the design and scene loaders call: it turns every way the text can fail to be
JSON into one :class:`Unreadable` line of one shape (the source, the line and column or the JSON
pointer, what is wrong, the fix), so a mistake reads the same in a design as in a scene.
"""
from __future__ import annotations

import json
import re
import sys

__all__ = ["DuplicateKey", "Unreadable", "loads", "parse", "pointer_token"]


class Unreadable(ValueError):
    """The one-line reason a text is not a JSON document a loader can read. ``not_json``: binary
    data or a syntax error (the text is not JSON at all, so it may be a file of another kind), rather
    than JSON beyond a limit or with a key given twice."""

    def __init__(self, message: str, not_json: bool):
        super().__init__(message)
        self.not_json = not_json


def parse(text: str | bytes, source: str, kind: str):
    """The JSON value of ``text`` (UTF-8 bytes or str), or :class:`Unreadable`: one line naming
    ``source`` and the place, and telling what a ``kind`` ("design", "scene") must be."""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as error:
            raise Unreadable(f"{source}: /: binary data, not UTF-8 text ({error.reason} at byte "
                             f"{error.start}); a {kind} is a UTF-8 JSON file", not_json=True) from None
    try:
        document = loads(text)
    except DuplicateKey as error:
        raise Unreadable(f"{source}: {error}; keep one of them (JSON readers would silently take the last)",
                         not_json=False) from None
    except json.JSONDecodeError as error:
        raise Unreadable(f"{source}: line {error.lineno} column {error.colno}: not JSON ({error.msg}); "
                         f"a {kind} is a JSON object: fix the syntax there", not_json=True) from None
    except RecursionError:
        raise Unreadable(f"{source}: /: the JSON is nested too deeply; a {kind} is a flat JSON object",
                         not_json=False) from None
    except ValueError:              # Python's limit on the digits of an integer (sys.get_int_max_str_digits)
        raise Unreadable(f"{source}: /: a number has more than {sys.get_int_max_str_digits()} digits; "
                         "write it with fewer (e.g. 1e300)", not_json=False) from None
    surrogate = _lone_surrogate(document) if LONE_SURROGATE_ESCAPE.search(text) else None
    if surrogate is not None:
        raise Unreadable(f"{source}: {surrogate}: the string holds half of a UTF-16 surrogate pair "
                         "(an escape \\ud800 to \\udfff alone), which UTF-8 cannot hold, so it could not be written "
                         "back; write the character itself", not_json=False)
    return document


LONE_SURROGATE_ESCAPE = re.compile(r"\\u[dD][89a-fA-F]")
"""The escape of a UTF-16 surrogate: json.loads joins a pair into one character and leaves one alone
as it is, a str no UTF-8 writer takes (an export's, a save's)."""


def _lone_surrogate(document) -> str | None:
    """The JSON pointer of the first string (a key or a value) of ``document`` that holds a lone
    surrogate, or None."""
    stack = [(document, "")]
    while stack:
        node, pointer = stack.pop()
        children = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
        for key, child in children:
            here = f"{pointer}/{pointer_token(key)}"
            for text in (key, child):
                if isinstance(text, str) and not _utf8(text):
                    return here
            stack.append((child, here))
    return None


def _utf8(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


class DuplicateKey(ValueError):
    """``key`` appears more than once in the object at JSON pointer ``pointer`` ("" for the root)."""

    def __init__(self, pointer: str, key: str):
        super().__init__(f"{pointer or '/'}: the key {json.dumps(key)} is given twice in one object")
        self.pointer = pointer
        self.key = key


def loads(text: str):
    """The JSON value of ``text``; :class:`DuplicateKey` for the first object to be completed (an inner
    one before the one holding it) that names a key twice and is still in the document (one held by
    the value a repeated key dropped is not: the object that repeats that key is named)."""
    repeated = []

    def pairs(items):
        obj = {}
        for key, value in items:
            if key in obj:
                repeated.append((obj, key))
            obj[key] = value
        return obj

    document = json.loads(text, object_pairs_hook=pairs)
    if repeated:
        pointers = _object_pointers(document)          # one walk, however many objects repeat a key
        for obj, key in repeated:
            if id(obj) in pointers:
                raise DuplicateKey(pointers[id(obj)], key)
    return document


def _object_pointers(document) -> dict:
    """``id(object)`` -> the JSON pointer (RFC 6901) of every object in ``document``."""
    pointers = {}
    stack = [(document, "")]
    while stack:
        node, pointer = stack.pop()
        if isinstance(node, dict):
            pointers[id(node)] = pointer
            children = node.items()
        elif isinstance(node, list):
            children = enumerate(node)
        else:
            continue
        for key, child in children:
            if isinstance(child, (dict, list)):     # (a number's pointer is never asked for)
                stack.append((child, f"{pointer}/{pointer_token(key)}"))
    return pointers


def pointer_token(key) -> str:
    """A JSON Pointer reference token for a key or an index (RFC 6901) as a message shows it: a character
    that does not print (a newline, an escape sequence's ESC, half a surrogate pair) as its Python escape,
    so that the message stays one line, cannot drive the terminal, and can be written as UTF-8."""
    token = str(key).replace("~", "~0").replace("/", "~1")
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in token)
