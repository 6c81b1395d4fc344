"""The marks of the key buttons (the fields', the wind panel's), one rule for every panel."""
from __future__ import annotations


def key_mark(keyed: bool, animated: bool) -> str:
    """A key button's mark: "◆" a key at the current time, "◇" animated without one here, "+" not animated."""
    return "◆" if keyed else "◇" if animated else "+"
