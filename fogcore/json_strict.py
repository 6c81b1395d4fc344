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
                stack.append((child, f"{pointer}/{str(key).replace('~', '~0').replace('/', '~1')}"))
    return pointers
