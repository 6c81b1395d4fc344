"""The ``fogdesign`` command line: one argparse entry point, a subcommand per task.

Every subcommand turns bad input into one-line messages on stderr, never a
traceback: exit status 2 for a bad flag, 1 for a bad file (the rule is
:class:`fogcore.errors.UsageError`'s).
"""
from __future__ import annotations

import argparse
import errno
import os
import re
import sys
from collections import Counter

from . import __version__, new_command
from .errors import DesignError, UsageError


def _cmd_validate(args) -> int:
    from . import io, validation

    status = 0
    for path in args.files:
        try:
            design = io.load(path)
        except DesignError as error:
            for problem in error.problems:
                print(problem, file=sys.stderr)
            status = 1
            continue
        warnings = validation.validate(design)
        counts = Counter(t.type for t in design.terms)
        kinds = ", ".join(f"{n} {k}" for k, n in counts.items()) or "no terms"
        label = f" {design.name!r}" if design.name else ""
        print(f"{path}: valid fog design{label}: {len(design.terms)} term{'s' if len(design.terms) != 1 else ''} ({kinds}), "
              f"{len(warnings)} warning{'s' if len(warnings) != 1 else ''}")
        for warning in warnings:
            print(f"{path}: warning: {warning}")
    return status


def _cmd_schema(args) -> int:
    from . import schema

    sys.stdout.write(schema.text())
    return 0


NEGATIVE_VALUE = re.compile(r"^-\.?\d")
"""A value that starts with '-' and is no flag: a minus then a digit (no flag of fogdesign's looks so):
a number (``-2.5``, ``-1e-3``), a comma list (``--bounds -100,0,-100,100,40,100``), a range
(``--time -2:2:0.5``, ``--frames -1:3``) or a size (``--size -800x600``), which the flag's own parser
then takes or refuses with its fix. argparse's own test knows plain numbers only, and took the rest
for an unknown flag (``argument --time: expected one argument``)."""


class OneLineParser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line (argparse prints its usage first), exit 2, and which
    takes :data:`NEGATIVE_VALUE` text as a flag's value. The subcommands' parsers are of the same class
    (``add_subparsers`` makes its own kind)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_VALUE      # argparse keeps its test here

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")

    def parse_known_args(self, args=None, namespace=None):
        """As argparse's, but a subcommand's own parser (one without subcommands) refuses what it does
        not know itself: argparse hands those leftovers up to the top parser, whose error would point
        at ``fogdesign --help``, which lists none of the subcommand's flags."""
        namespace, extras = super().parse_known_args(args, namespace)
        if extras and self._subparsers is None:
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return namespace, extras


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="fogdesign",
        description="Design, render and export non-homogeneous fog (Biri, Michelin and Arques 2002).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    p = sub.add_parser("validate", help="check design files and report problems and warnings",
                       description="Load each design FILE as the editor and the renderer would: a summary line "
                                   "and its warnings on stdout, one line per problem on stderr; exit 1 if any "
                                   "file is not a valid design.")
    p.add_argument("files", nargs="+", metavar="FILE", help="fog design files (.json)")
    p.set_defaults(run=_cmd_validate)
    p = sub.add_parser("schema", help="print the JSON Schema of the design file (generated from the field descriptions)",
                       description="Print the JSON Schema (draft 2020-12) of the fog design format, version 1, "
                                   "generated from the field descriptions: fogdesign schema > fog-design-v1.schema.json")
    p.set_defaults(run=_cmd_schema)
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    new_command.register(sub)
    from .export.formats import register as register_export

    register_export(sub)
    for register in _extensions():
        register(sub)
    return parser


def _extensions():
    """Subcommands contributed by the layers above the core (renderer, editor)."""
    found = []
    for module in ("fogcore.render.cli", "fogcore.render.animate_cli", "app.cli"):
        try:
            mod = __import__(module, fromlist=["register"])
        except ModuleNotFoundError as error:
            if error.name and module.startswith(error.name):
                continue  # that layer is not written or not installed
            raise
        found.append(mod.register)
    return found


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "run", None) is None:
        # Plain `fogdesign` opens the editor, as `fogdesign edit` does.
        args = parser.parse_args(["edit"]) if "edit" in _subcommands(parser) else None
        if args is None:
            parser.print_help()
            return 0
    try:
        return args.run(args)
    except DesignError as error:        # the first problem and how many more (validate lists them all)
        print(f"fogdesign: {error}", file=sys.stderr)
        return 1
    except UsageError as error:
        print(f"fogdesign: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # the reader of the output went away (fogdesign schema | head -1): nothing is wrong to report;
        # stdout goes to devnull so that the interpreter's last flush does not raise again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except Exception as error:  # a bug: say so in one line; FOGDESIGN_DEBUG=1 shows the traceback
        if _output_failed(error):   # the standard output cannot take the text (fogdesign schema > /dev/full)
            print(f"fogdesign: cannot write the output: {error.strerror}; write it where there is room",
                  file=sys.stderr)
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # (the last flush fails too)
            return 1
        if os.environ.get("FOGDESIGN_DEBUG"):
            raise
        print(f"fogdesign: internal error: {type(error).__name__}: {error} "
              "(please report it; FOGDESIGN_DEBUG=1 shows the traceback)", file=sys.stderr)
        return 3


def _output_failed(error: BaseException) -> bool:
    """A write to the standard output that failed for want of room or of a device: an OSError with
    no file name (the commands name the files they write in their own messages)."""
    return (isinstance(error, OSError) and error.filename is None
            and error.errno in (errno.ENOSPC, errno.EIO, errno.EFBIG))


def _subcommands(parser: argparse.ArgumentParser) -> set[str]:
    for action in parser._subparsers._group_actions:  # argparse keeps them here
        return set(action.choices)
    return set()


if __name__ == "__main__":
    sys.exit(main())
