"""The loader says exactly what it said before it was rebuilt on the family registry.

``data/loader_golden.jsonl`` was recorded from the hand-written loader (main at
cef3f27) by ``data/make_loader_golden.py``: about 8,000 documents, each a base
document with mutations at and around every field (each edge value, wrong types,
missing and extra fields). Every refusal must give the same problems word for
word and in the same order; every design that loads must save to the same text
and draw the same warnings (deliberate exceptions: :data:`FIXES`). ``data/broken/`` holds sample broken files and what
``fogdesign validate`` printed for them.
"""
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from fogcore.format_fields import MAX_TIME

DATA = Path(__file__).resolve().parent / "data"
sys.path.insert(0, str(DATA))

import make_loader_golden as golden  # noqa: E402


def _corpus():
    lines = (DATA / "loader_golden.jsonl").read_text("utf-8").splitlines()
    return json.loads(lines[0])["bases"], [json.loads(line) for line in lines[1:]]


BASES, CASES = _corpus()


def test_corpus_is_the_recorded_one():
    """The generator still makes the recorded documents (so the replay below tests what it says)."""
    assert [{"base": c["base"], "mutations": c["mutations"]} for c in CASES] == \
        json.loads(json.dumps(golden.cases()))
    assert len(CASES) > 8000 and sum("problems" in c for c in CASES) > 6000


FIXES = (
    # The hand-written loader took true, false or "1" inside a track key's list for a number
    # (numpy converts them); the schema never allowed it and now neither does the loader.
    "is not a number; give numbers in the target's shape",
    # It kept NaN in a field it did not know, and the design could then not be saved.
    "NaN and infinities are not allowed, even in a field this version does not know",
    # Finite but huge numbers in terms (a sphere's radius of 1e308) overflowed the model, the float32
    # uniforms and the volume bake; the families' fields now have upper bounds (fogcore.families.base).
    "is out of range; it must be <= 1e+09", "is out of range; it must be >= -1e+09",
    "is out of range; it must be <= 1e+18",
    # The same for the design's own numbers (distances, the glow, the wind, times): they now have upper
    # bounds too (fogcore.format_fields), as huge ones made the uniforms inf and the wind overflow.
    "is out of range; it must be <= 1000", "is out of range; it must be <= 10000",
    "is out of range; it must be >= -10000", "is out of range; it must be <= 100000",
    "is out of range; it must be >= -100000",
    # A track value of 10**400 (an integer no float holds) was "does not match the target's shape",
    # written out in its 401 digits: the only number the schema leaves unbounded now says what the others say.
    "the number is too large; give a finite number in the target's shape",
)


REWORDED = (
    # Messages that name a field's allowed values name the upper bounds those fields now have.
    ("give a list of 3 numbers in [-1e+09, 1e+09]", "give a list of 3 numbers"),
    ("give a number in (0, 1e+09] or a list of", "give a number > 0 or a list of"),
    ("give a list of 3 numbers in [0, 1000]", "give a list of 3 numbers"),
    ("give a list of 3 numbers in [-10000, 10000]", "give a list of 3 numbers"),
)


def in_old_words(got: dict) -> dict:
    """``got`` with the :data:`REWORDED` messages put back in the words the corpus recorded."""
    if "problems" not in got:
        return got
    problems = []
    for problem in got["problems"]:
        for new, old in REWORDED:
            problem = problem.replace(new, old)
        problems.append(problem)
    return got | {"problems": problems}


def fixed(expected, got) -> bool:
    """A deliberate change: the outcome differs only by problems of a fixed bug.

    A document that loaded may now be refused for them; one that was refused keeps its
    problems, but those found after the design's fields (the animation's, read only
    when the rest is valid) may no longer be reached, and a key is no longer compared with
    the one before it when either time is now out of range (the key is refused for its own
    time, or the one before it was left out).
    """
    problems = got.get("problems", [])
    rest = [p for p in problems if not any(words in p for words in FIXES)]
    if len(rest) == len(problems):
        return False
    if "saved" in expected:
        return not rest
    before = [p for p in expected["problems"] if not _after_a_refused_time(p)]
    return before[:len(rest)] == rest and (
        rest == before or all("/animation" in p for p in before[len(rest):]))


def _after_a_refused_time(problem: str) -> bool:
    """A key's "T is not after the previous key (P)" where T or P is beyond the times' bound (MAX_TIME)."""
    found = re.search(r"/t: (\S+) is not after the previous key \(([^)]*)\)", problem)
    return found is not None and max(abs(float(found.group(1))), abs(float(found.group(2)))) > MAX_TIME


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the corpus holds extreme designs (weights of 1e308)
@pytest.mark.parametrize("chunk", range(8))
def test_loader_outcomes_are_unchanged(chunk):
    changed = []
    for case in CASES[chunk::8]:
        document = golden.mutate(BASES[case["base"]], case["mutations"])
        expected = {k: case[k] for k in ("problems", "saved", "warnings") if k in case}
        got = in_old_words(golden.outcome(document))
        if got != expected and not fixed(expected, got):
            changed.append((case["base"], case["mutations"], expected, got))
    assert not changed, f"{len(changed)} outcomes changed; first: {changed[0]}"


def test_validate_prints_the_same_on_the_broken_samples():
    broken = DATA / "broken"
    files = sorted(p.name for p in broken.glob("*.json"))
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", "validate", *files], cwd=broken,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 1
    assert result.stderr == (broken / "expected-stderr.txt").read_text("utf-8")
    assert result.stdout == (broken / "expected-stdout.txt").read_text("utf-8")
