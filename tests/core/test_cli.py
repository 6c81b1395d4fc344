"""`fogdesign validate`: exit codes, one line per problem, never a traceback."""
import json
import subprocess
import sys

from samples import FULL


def run(*args):
    return subprocess.run([sys.executable, "-m", "fogcore.cli", *args], capture_output=True, text=True, timeout=120)


def test_valid_design_prints_a_summary(tmp_path):
    path = tmp_path / "good.json"
    path.write_text(json.dumps(FULL))
    result = run("validate", str(path))
    assert result.returncode == 0, result.stderr
    assert f"{path}: valid fog design 'everything': 11 terms" in result.stdout
    assert "cosine" in result.stdout and result.stderr == ""


def test_invalid_design_exits_1_with_one_line_per_problem(tmp_path):
    bad = dict(FULL, terms=[{"type": "cosine", "weight": 1, "direction": [0, 0, 0], "wavelength": -2}])
    bad.pop("animation")
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    result = run("validate", str(path))
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 2 and all(line.startswith(f"{path}: /terms/0/") for line in lines)
    assert "Traceback" not in result.stderr


def test_several_files_and_a_missing_one(tmp_path):
    good = tmp_path / "good.json"
    good.write_text(json.dumps(FULL))
    result = run("validate", str(good), str(tmp_path / "nope.json"), str(tmp_path))
    assert result.returncode == 1
    assert "valid fog design" in result.stdout
    assert "nope.json: no such file" in result.stderr and "is a folder" in result.stderr
    assert "Traceback" not in result.stderr


def test_warnings_are_printed_but_do_not_fail(tmp_path):
    doc = {"format": "fogdesign", "version": 1, "terms": [
        {"type": "cosine", "weight": 0.02, "direction": [1, 0, 0], "wavelength": 50.0},
        {"type": "polynomial", "weight": 0.01, "axes": [[0, 0, 1]], "half_width": 10, "control": [1.0, 0.0]}]}
    path = tmp_path / "warn.json"
    path.write_text(json.dumps(doc))
    result = run("validate", str(path))
    assert result.returncode == 0
    assert "2 warnings" in result.stdout
    assert "negative" in result.stdout and "do not meet" in result.stdout


def test_usage_error_exits_2():
    assert run("validate").returncode == 2


def test_one_term_is_singular(tmp_path):
    path = tmp_path / "one.json"
    path.write_text(json.dumps({"format": "fogdesign", "version": 1, "terms": [{"type": "constant", "weight": 0.01}]}))
    result = run("validate", str(path))
    assert ": 1 term (1 constant), 0 warnings" in result.stdout, result.stdout


def _leaf_parsers():
    """(``fogdesign SUB [FORMAT]``, its parser) for every subcommand, export formats one by one."""
    import argparse

    from fogcore.cli import build_parser

    def walk(parser):
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]   # argparse keeps them here
        if not subs:
            yield parser.prog, parser
        for action in subs:
            for child in action.choices.values():
                yield from walk(child)

    return list(walk(build_parser()))


def test_every_subcommand_says_what_it_does_and_what_each_flag_means():
    """``fogdesign validate --help`` (and schema, edit, bench-editor) showed the usage and the flags'
    names alone: no line saying what the command does, and bench-editor's --design/--scene/--size/
    --steps had no word on what they are. Every subcommand's --help now has a description and a help
    text for each argument."""
    leaves = _leaf_parsers()
    assert len(leaves) >= 16
    missing = [f"{prog}: description" for prog, p in leaves if not (p.description or "").strip()]
    missing += [f"{prog} {a.dest}: help" for prog, p in leaves for a in p._actions
                if a.dest != "help" and not (a.help or "").strip()]
    assert missing == []


def test_output_into_a_closed_pipe_is_no_internal_error():
    """``fogdesign schema | head -1``: once the reader has gone, the write fails with EPIPE; that is
    no bug to report (it said "internal error: BrokenPipeError ... please report it", exit 3)."""
    import os

    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        run = subprocess.run([sys.executable, "-m", "fogcore.cli", "schema"], stdout=write_end,
                             stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(write_end)
    assert (run.returncode, run.stderr) == (1, "")


def test_output_onto_a_full_device_is_one_line_not_an_internal_error():
    """``fogdesign schema > /dev/full``: the write fails with ENOSPC. It said "internal error: OSError
    ... please report it" (exit 3); it says the output could not be written, in one line, exit 1."""
    with open("/dev/full", "w") as full:
        run = subprocess.run([sys.executable, "-m", "fogcore.cli", "schema"], stdout=full,
                             stderr=subprocess.PIPE, text=True, timeout=120)
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 1 and len(lines) == 1, run.stderr
    assert lines[0].startswith("fogdesign: cannot write the output: No space left on device")
