"""``json.loads`` that refuses a key given twice in one object (the design and scene files).

The standard library keeps the last of two equal keys without a word, so a design whose term says
``"weight"`` twice loads with one of them ignored. :func:`loads` raises :class:`DuplicateKey` instead,
with the JSON pointer of the object (RFC 6901) and the key, for the caller's one-line error.
Everything else (syntax errors, nesting, huge integers) is the standard library's, raised as it
raises it.
"""
from __future__ import annotations

import json

__all__ = ["DuplicateKey", "loads"]


class DuplicateKey(ValueError):
    """``key`` appears more than once in the object at JSON pointer ``pointer`` ("" for the root)."""

    def __init__(self, pointer: str, key: str):
        super().__init__(f"{pointer or '/'}: the key {json.dumps(key)} is given twice in one object")
        self.pointer = pointer
        self.key = key


def loads(text: str):
    """The JSON value of ``text``; :class:`DuplicateKey` for the first object (in reading order)
    that names a key twice."""
    repeated = []

    def pairs(items):
        obj = {}
        for key, value in items:
            if key in obj and not repeated:
                repeated.append((obj, key))
            obj[key] = value
        return obj

    document = json.loads(text, object_pairs_hook=pairs)
    if repeated:
        obj, key = repeated[0]
        raise DuplicateKey(_pointer_of(document, obj) or "", key)
    return document


def _pointer_of(node, target, pointer: str = ""):
    """The JSON pointer of the object ``target`` (by identity) inside ``node``, or None."""
    if node is target:
        return pointer
    if isinstance(node, dict):
        children = node.items()
    elif isinstance(node, list):
        children = enumerate(node)
    else:
        return None
    for key, child in children:
        token = str(key).replace("~", "~0").replace("/", "~1")
        found = _pointer_of(child, target, f"{pointer}/{token}")
        if found is not None:
            return found
    return None
