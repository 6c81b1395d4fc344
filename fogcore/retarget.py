"""Tracks that follow their terms when the list of terms changes.

A track points at a term by its index (``/terms/2/weight``). When terms are
inserted, removed, moved or duplicated, :func:`follow_terms` rewrites the
targets so each track stays on the term it animated: a removed term's tracks
go with it, a duplicated term's are copied onto the copy, and tracks of fog
settings (``/fog_color`` ...) are left alone.
"""
from __future__ import annotations

from dataclasses import replace

from .animation import pointer_tokens
from .design import FogDesign


def follow_terms(design: FogDesign, terms, origin) -> FogDesign:
    """``design`` with ``terms`` as its terms and its tracks moved along.

    ``origin[i]`` is the index, in ``design.terms``, of the term that new term ``i``
    is (or a copy of), or None for a term that is new.
    """
    terms = tuple(terms)
    if len(origin) != len(terms):
        raise ValueError(f"origin has {len(origin)} entries for {len(terms)} terms")
    if design.animation is None or not design.animation.tracks:
        return replace(design, terms=terms)
    places: dict[int, list[int]] = {}
    for new, old in enumerate(origin):
        if old is not None:
            places.setdefault(old, []).append(new)
    tracks = []
    for track in design.animation.tracks:
        tokens = pointer_tokens(track.target)
        if len(tokens) < 2 or tokens[0] != "terms":
            tracks.append(track)
            continue
        rest = "".join("/" + t.replace("~", "~0").replace("/", "~1") for t in tokens[2:])
        tracks.extend(replace(track, target=f"/terms/{new}{rest}") for new in places.get(int(tokens[1]), ()))
    return replace(design, terms=terms, animation=replace(design.animation, tracks=tuple(tracks)))
