"""Text that Qt shows in a menu, a group box's title or an undo action, written as it is."""
from __future__ import annotations


def menu_text(name: str) -> str:
    """``name`` (a camera's, a file's path, a term's) as a menu item or a title shows it: an ``&`` in it
    is an ``&``, not the underline of an Alt letter ('R&D' showed as 'RD', and Alt+D went to it)."""
    return name.replace("&", "&&")
