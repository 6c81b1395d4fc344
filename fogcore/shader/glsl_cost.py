"""Operation counts of the generated GLSL: what one texel costs, per term family, read off the source.

:func:`operation_counts` parses a :class:`~fogcore.shader.glsl.FogShader`'s library into its functions
and counts, per function with every library function it calls inlined (recursively):

* ``transcendental``: calls of exp, exp2, log, log2, pow, sin, cos, tan, atan, sqrt, inversesqrt;
* ``divisions``: ``/`` operators (not those between two literals, which the compiler folds);
* ``multiplies``, ``additions`` (binary ``+`` and ``-``), ``selects`` (``?:``), ``comparisons``;

a ``for`` loop with a literal bound (the Gauss-Legendre nodes) counts its body that many times; a
loop bounded by a constant name (the tile walk, ``FOG_MAX_TILE_STEPS``) counts one iteration and is
listed in ``loops``. GLSL built-ins other than the transcendental ones (dot, cross, mix, clamp,
min, max, abs, floor, sign, length, normalize) are counted under ``builtins``, since their cost
depends on the width. The counts are of the source text, so branches that llvmpipe runs both of
(every ``?:`` and ``if``) count both sides, as llvmpipe executes them.

``fogdesign bench --json`` writes them per code family of each benchmarked design
(:func:`family_counts`), so that a change of a template shows in its figures.
"""
from __future__ import annotations

import re
from functools import lru_cache

__all__ = ["operation_counts", "family_counts", "KINDS"]

KINDS = ("transcendental", "divisions", "multiplies", "additions", "selects", "comparisons", "builtins")
TRANSCENDENTAL = ("exp", "exp2", "log", "log2", "pow", "sin", "cos", "tan", "atan", "sqrt", "inversesqrt")
BUILTINS = ("dot", "cross", "mix", "clamp", "min", "max", "abs", "floor", "sign", "length", "normalize",
            "step", "fract", "any", "all", "equal", "notEqual", "lessThanEqual", "greaterThan")

_FUNCTION = re.compile(r"\b(?:float|vec[234]|bool|void|int|ivec[234])\s+([A-Za-z_]\w*)\s*\(([^)]*)\)\s*\{")
_LOOP = re.compile(r"\bfor\s*\(\s*int\s+\w+\s*=\s*0\s*;\s*\w+\s*<=?\s*([A-Za-z_0-9]+)\s*;[^)]*\)\s*\{")
_CALL = re.compile(r"\b([A-Za-z_]\w*)\s*\(")
_NUMBER = r"\d+\.?\d*(?:e-?\d+)?"
_LITERAL_PRODUCT = re.compile(rf"(?<![\w.)]){_NUMBER}[*/]{_NUMBER}(?![\w.(])")


def _strip_comments(source: str) -> str:
    source = re.sub(r"/\*.*?\*/", " ", source, flags=re.S)
    return re.sub(r"//[^\n]*", " ", source)


def _block(text: str, open_index: int) -> tuple[str, int]:
    """The text inside the brace at ``open_index`` and the index after its closing brace."""
    depth = 0
    for i in range(open_index, len(text)):
        if text[i] == "{":
            depth += 1
        elif text[i] == "}":
            depth -= 1
            if depth == 0:
                return text[open_index + 1:i], i + 1
    raise ValueError("unbalanced braces in the GLSL source")


def _functions(source: str) -> dict:
    """Function name -> body text (the longest of overloads)."""
    text = _strip_comments(source)
    out = {}
    for match in _FUNCTION.finditer(text):
        body, _ = _block(text, match.end() - 1)
        if len(body) > len(out.get(match.group(1), "")):
            out[match.group(1)] = body
    return out


def _flat_counts(text: str, functions: dict, totals) -> tuple[dict, list]:
    counts = dict.fromkeys(KINDS, 0)
    loops = []
    for match in _CALL.finditer(text):
        name = match.group(1)
        if name in TRANSCENDENTAL:
            counts["transcendental"] += 1
        elif name in BUILTINS:
            counts["builtins"] += 1
        elif name in functions:
            inner, inner_loops = totals(name)
            for k in KINDS:
                counts[k] += inner[k]
            loops += inner_loops
    squeezed = re.sub(r"\s+", "", text)
    squeezed = _LITERAL_PRODUCT.sub("C", squeezed)       # literal * or / literal: folded by the compiler
    counts["divisions"] += squeezed.count("/")
    counts["multiplies"] += len(re.findall(r"(?<![*=])\*(?!=)", squeezed)) + squeezed.count("*=")
    counts["additions"] += len(re.findall(r"(?<=[\w.)\]])[+-](?![+=-])", squeezed)) + len(re.findall(r"[+-]=", squeezed))
    counts["selects"] += squeezed.count("?")
    counts["comparisons"] += len(re.findall(r"<=|>=|==|!=|(?<![<>])[<>](?![<>=])", squeezed))
    return counts, loops


def _counts_with_loops(body: str, functions: dict, totals, constants: dict) -> tuple[dict, list]:
    counts = dict.fromkeys(KINDS, 0)
    loops = []
    rest, position = "", 0
    for match in _LOOP.finditer(body):
        if match.start() < position:
            continue            # (a loop inside a loop already counted)
        inner, end = _block(body, match.end() - 1)
        rest += body[position:match.start()]
        position = end
        bound = match.group(1)
        times = int(bound) if bound.isdigit() else int(constants.get(bound, 1)) if bound in constants else 1
        if not bound.isdigit():
            loops.append(bound)
            times = 1
        inner_counts, inner_loops = _counts_with_loops(inner, functions, totals, constants)
        loops += inner_loops
        for k in KINDS:
            counts[k] += times * inner_counts[k]
    rest += body[position:]
    flat, flat_loops = _flat_counts(rest, functions, totals)
    for k in KINDS:
        counts[k] += flat[k]
    return counts, loops + flat_loops


def operation_counts(source: str) -> dict:
    """Function name -> {kind: count, ..., "loops": [loop bounds counted once]} for every function
    of the GLSL ``source``, with the library functions it calls inlined."""
    functions = _functions(source)
    constants = dict(re.findall(r"const\s+int\s+(\w+)\s*=\s*(\d+)", source))
    memo: dict = {}

    def totals(name):
        if name not in memo:
            memo[name] = (dict.fromkeys(KINDS, 0), [])     # (recursion guard; GLSL has none)
            memo[name] = _counts_with_loops(functions[name], functions, totals, constants)
        return memo[name]

    return {name: {**totals(name)[0], "loops": sorted(set(totals(name)[1]))} for name in functions}


@lru_cache(maxsize=64)
def _family_counts_for(key) -> dict:
    from .glsl import _shader_for_key

    shader = _shader_for_key(key)
    counts = operation_counts(shader.source)
    out = {}
    for use in shader.description.codes:
        code = use.code
        for slot in use.slots:
            if code.per_term:
                shape, tiling = slot.signature
                label = f"{code.name} {'x'.join(str(n - 1) for n in shape)}/{tiling}"
                name = f"fog_tau_{code.array_name}{slot.index}"
            else:
                label, name = code.name, f"fog_tau_{code.name}"
            entry = out.setdefault(label, {"terms": 0, "per_term": counts[name]})
            entry["terms"] += 1
    out["per texel (fog_transmittance_ray)"] = {"terms": 1, "per_term": counts["fog_transmittance_ray"]}
    return out


def family_counts(design) -> dict:
    """Per code family of ``design`` (a label such as ``point`` or ``polynomial 4/periodic``): its
    number of terms and the operation counts of one term's ``fog_tau``; and the whole closed form of
    one texel (``fog_transmittance_ray``, every term and the view rules)."""
    from .glsl import FogShader

    return _family_counts_for(FogShader.from_design(design).description.key)


def texel_counts(structure_key) -> dict:
    """The operation counts of one texel's whole closed form (``fog_transmittance_ray``) for the
    design structure ``structure_key`` (a FogShader's ``description.key``)."""
    return _family_counts_for(structure_key)["per texel (fog_transmittance_ray)"]["per_term"]
