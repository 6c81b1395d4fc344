"""The exception types for invalid designs and for bad command-line values."""
from __future__ import annotations


class DesignError(ValueError):
    """An invalid fog design.

    ``problems`` lists every problem found, each a one-line message of the form
    ``FILE: /json/pointer: what is wrong; what is allowed``. ``str(error)`` is
    the first of them (with a count of the others), so that a plain
    ``print(error)`` is one readable line.
    """

    def __init__(self, problems: list[str] | str):
        if isinstance(problems, str):
            problems = [problems]
        self.problems = list(problems)
        text = self.problems[0] if self.problems else "invalid fog design"
        if len(self.problems) > 1:
            text += f" (and {len(self.problems) - 1} more problem{'s' if len(self.problems) > 2 else ''})"
        super().__init__(text)


class UsageError(ValueError):
    """A bad command-line value (a flag's text, an output path); the message is the one line
    printed, naming the flag and the fix.

    Every ``fogdesign`` subcommand exits 2 for one: a flag whose text does not parse or is out of
    range, or a path a flag names that cannot serve (a folder where a file is wanted, a folder that
    does not exist, a file of the user's the export would replace: :mod:`fogcore.overwrite`). A file
    that does not load (a design, a scene) or a write that fails exits 1."""


def cannot_read(path, error: OSError) -> str:
    """The one line for a design or scene file (or a mesh, a material file) that the system will not
    let us read: ``error`` is what opening or reading it raised (permission denied, an I/O error)."""
    return f"{path}: cannot be read ({error.strerror or error}); check the path and permissions"
