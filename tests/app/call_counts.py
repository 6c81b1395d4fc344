"""Spies that count calls: for tests that a piece of work (a file parsed, a scene read) is done once."""
from __future__ import annotations


def counted(calls: dict, name: str, real):
    """``real`` wrapped to add 1 to ``calls[name]`` each time it is called, then call it as it is."""
    def spy(*args, **kwargs):
        calls[name] += 1
        return real(*args, **kwargs)
    return spy
