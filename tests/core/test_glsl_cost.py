"""fogcore.shader.glsl_cost: operation counts read off GLSL source, calls inlined, literal loops unrolled."""
from pathlib import Path

from fogcore import io
from fogcore.shader.glsl import FogShader
from fogcore.shader.glsl_cost import family_counts, operation_counts

SCENES = Path(__file__).resolve().parents[2] / "scenes"

SOURCE = """
float helper(float x) { return exp(x) / (x + 1.0) * 2.0; }   // 1 transc, 1 div, 1 mul, 1 add
float looped(float x) {
    float acc = 0.0;
    for (int g = 0; g < 3; ++g) { acc += helper(x) * 0.5; }  // 3 x (helper + 1 mul + 1 add)
    return acc > 0.0 ? acc : -acc;                            // 1 select, 1 comparison
}
float walked(float x) {
    for (int k = 0; k <= FOG_MAX_TILE_STEPS; ++k) { x = sqrt(x) - 1.0 / 3.0; }   // literal / literal: folded
    return x;
}
"""


def test_counts_inline_calls_and_unroll_literal_loops():
    counts = operation_counts(SOURCE)
    assert {k: counts["helper"][k] for k in ("transcendental", "divisions", "multiplies", "additions")} == \
        {"transcendental": 1, "divisions": 1, "multiplies": 1, "additions": 1}
    looped = counts["looped"]
    assert (looped["transcendental"], looped["divisions"], looped["multiplies"], looped["additions"]) == (3, 3, 6, 6)
    assert (looped["selects"], looped["comparisons"]) == (1, 1) and looped["loops"] == []
    walked = counts["walked"]
    assert (walked["transcendental"], walked["divisions"], walked["additions"]) == (1, 0, 1)
    assert walked["loops"] == ["FOG_MAX_TILE_STEPS"]


def test_the_point_forms_take_one_division_and_one_transcendental_call():
    """The division is fog_atan2's (its range reduction), the call inversesqrt: the atan is a polynomial."""
    counts = operation_counts(FogShader.from_design(io.load(SCENES / "fig8-point-potentials.json")).source)
    assert (counts["fog_atan_form"]["divisions"], counts["fog_atan_form"]["transcendental"]) == (1, 1)
    assert counts["fog_tau_point"]["transcendental"] == 1


def test_family_counts_of_mix16():
    families = family_counts(io.load(SCENES / "mix16.json"))
    assert families["cosine"]["terms"] == 4 and families["cosine"]["per_term"]["transcendental"] == 2
    assert families["polynomial 2x2/periodic"]["per_term"]["loops"] == ["FOG_MAX_TILE_STEPS"]
    total = families["per texel (fog_transmittance_ray)"]["per_term"]["transcendental"]
    assert total == sum(f["terms"] * f["per_term"]["transcendental"] for k, f in families.items()
                        if not k.startswith("per texel")) + 1     # + the exp of f = exp(-tau)


def test_bench_groups_mix16s_terms_by_the_families_of_the_counts():
    """``fogdesign bench`` times each family's terms alone (bench.family_fog_ms): its groups are the
    operation counts' labels, and each holds the file's terms of that kind, in file order."""
    import json

    from fogcore.render.bench import family_terms

    design = io.load(SCENES / "mix16.json")
    groups = family_terms(design)
    counts = family_counts(design)
    assert {k for k in counts if not k.startswith("per texel")} | {"constant"} == set(groups)
    assert all(len(groups[k]) == counts[k]["terms"] for k in groups if k != "constant")
    raw = json.loads((SCENES / "mix16.json").read_text())["terms"]
    by_type = {}
    for term in raw:
        by_type[term["type"]] = by_type.get(term["type"], 0) + 1
    grouped = {}
    for label, terms in groups.items():
        assert len({t.type for t in terms}) == 1, label     # one kind per group
        grouped[terms[0].type] = grouped.get(terms[0].type, 0) + len(terms)
    assert grouped == by_type
    assert [t.type for t in groups["cosine"]] == ["cosine"] * 4
