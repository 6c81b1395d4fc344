"""``fogdesign bench``: the paper's Table 1 (frames per second by fog texture size) on this machine.

The countryside scene at 800x600; fog texture sizes 512x512, 512x256, 256x256, 256x128,
128x128 and full; methods texture, texture + aa (the paper's antialiasing), vertex (its
buffer method), pixel and adaptive; designs constant, fig 7 polynomials, fig 6 cosines, fig 8
point potentials and mix16 (16 terms of every type), and the scene without fog ("none").
Also the pixel and adaptive methods at 1280x720 and 1920x1080, and fixed-step marches
(march-8/32/128) with their largest error against the closed form over the frame.

Each record is the median of several GPU-synchronised frames after warm-up frames.

The issue's goals are measured apart (:func:`measure_goals`), all in one process and interleaved:
every round renders each configuration once, each design on its own renderer (so switching
design never recompiles), and a configuration's figure is the median over the rounds. The no-fog
baseline is the product's path without a design: the scene pass (linear colour + depth) and the
final full-screen pass that sRGB-encodes it into the output, the same pass that, with a design,
also composites the fog; nothing is skipped or added to either. Marching against the closed form
is compared at equal accuracy: the march gets the smallest N whose largest |f - f_closed| over the
frame is <= 0.01, and both are timed whole-frame and fog pass alone (``profile_passes``: the GPU is
drained before and after the pass), at a fog size where the fog is the cost.
"""
from __future__ import annotations

import json
import statistics
from pathlib import Path

import numpy as np

from .settings import RenderSettings

FOG_SIZES = [(512, 512), (512, 256), (256, 256), (256, 128), (128, 128), "full"]
METHODS = [("texture", False), ("texture", True), ("vertex", False)]
DESIGN_FILES = {
    "fig7": "fig7-polynomials.json",
    "fig6": "fig6-cosine-layers.json",
    "fig8": "fig8-point-potentials.json",
    "mix16": "mix16.json",
}
DESIGN_LABELS = {"none": "no fog", "constant": "constant", "fig7": "fig 7 polynomials",
                 "fig6": "fig 6 cosines", "fig8": "fig 8 potentials", "mix16": "mix16"}
MARCH_STEPS = (8, 32, 128)
MARCH_FOG_SIZE = (256, 256)
IMAGE = (800, 600)
LARGE_IMAGES = [(1280, 720), (1920, 1080)]


def scenes_dir() -> Path:
    """The bundled ``scenes/`` folder of the source tree."""
    return Path(__file__).resolve().parents[2] / "scenes"


def constant_design():
    """The paper's constant fog (Table 1's second row): 0.01 per metre (visibility about 300 m)."""
    from .. import io

    return io.from_dict({"format": "fogdesign", "version": 1, "name": "constant",
                         "fog_color": [0.78, 0.8, 0.84], "max_distance": 1000.0,
                         "terms": [{"type": "constant", "weight": 0.01}]}, source="<bench constant>")


def load_designs(folder: Path, names) -> dict:
    from .. import io

    designs = {}
    for name in names:
        if name == "none":
            designs[name] = None
        elif name == "constant":
            designs[name] = constant_design()
        else:
            designs[name] = io.load(folder / DESIGN_FILES[name])
    return designs


def time_frames(renderer, camera, size, settings, runs: int, warmup: int, t: float = 0.0) -> float:
    """Median frame time in ms of ``runs`` frames after ``warmup`` frames."""
    for _ in range(warmup):
        renderer.render(camera, size, settings, t=t)
    times = []
    for _ in range(runs):
        renderer.render(camera, size, settings, t=t)
        times.append(renderer.last_frame_ms)
    return float(statistics.median(times))


GOAL_ERROR = 0.01
GOAL_MARCH_FOG_SIZE = (512, 512)
GOAL_MIX16_SETTINGS = [("pixel", None), ("adaptive", None), ("texture", (512, 512)), ("texture", (640, 360)),
                       ("texture", (256, 256))]


def _interleaved(renderer, cases, rounds: int, warmup: int) -> dict:
    """cases: key -> (design, camera, size, settings). The cases take turns within every round; a turn
    is one untimed frame then the better of two timed ones; a case's figure is the median over the
    rounds of its frame time and pass times. One renderer: the programs of recent designs stay
    compiled, so a switch costs no compile."""
    for design, camera, size, settings in cases.values():
        renderer.set_design(design)
        for _ in range(warmup):
            renderer.render(camera, size, settings)
    frames = {key: [] for key in cases}
    passes = {key: {} for key in cases}
    for _ in range(rounds):
        for key, (design, camera, size, settings) in cases.items():
            renderer.set_design(design)
            renderer.render(camera, size, settings)   # untimed: a switch may reallocate the fog targets
            best = None
            for _ in range(2):                         # the turn's figure: the better of two frames
                renderer.render(camera, size, settings)
                if best is None or renderer.last_frame_ms < best[0]:
                    best = (renderer.last_frame_ms, dict(renderer.last_pass_ms))
            frames[key].append(best[0])
            for name, ms in best[1].items():
                passes[key].setdefault(name, []).append(ms)
            if settings.method == "adaptive":
                passes[key].setdefault("refined", []).append(renderer.last_refined)
    return {key: {"ms": float(statistics.median(frames[key])),
                  **{(f"{name}_ms" if name != "refined" else name): float(statistics.median(v))
                     for name, v in passes[key].items()}}
            for key in cases}


def adaptive_error(renderer, design, camera, size) -> dict:
    """The adaptive method's image against the pixel method's: the largest difference in 8-bit
    levels of the final image and of the transmittance view (grey = f), and the refined fraction."""
    out = {}
    renderer.set_design(design)
    for view in ("final", "transmittance"):
        images = {}
        for method in ("pixel", "adaptive"):
            renderer.render(camera, size, RenderSettings(method=method, view=view))
            images[method] = renderer.read_image().astype(int)
        out[f"{view}_levels"] = int(np.abs(images["pixel"] - images["adaptive"]).max())
    out["refined"] = float(renderer.last_refined)
    return out


def _march_error(renderer, camera, size, fog_size, n, closed) -> float:
    renderer.render(camera, size, RenderSettings(method=f"march-{n}", fog_size=fog_size))
    f = renderer.read_aux()["fog_transmittance"].astype(np.float64)
    return float(np.nanmax(np.abs(f - closed)))


def march_steps_for(renderer, camera, size, fog_size, tolerance: float = GOAL_ERROR, limit: int = 1024):
    """The smallest N whose march-N has max |f - f_closed| <= tolerance over the frame (doubling,
    then bisection), with its error; (None, error at ``limit``) if none up to ``limit`` does."""
    renderer.render(camera, size, RenderSettings(method="texture", fog_size=fog_size))
    closed = renderer.read_aux()["fog_transmittance"].astype(np.float64)
    errors = {}
    n, lo = 1, 0
    while True:
        errors[n] = _march_error(renderer, camera, size, fog_size, n, closed)
        if errors[n] <= tolerance:
            break
        if n >= limit:
            return None, errors[n], errors
        lo, n = n, min(2 * n, limit)
    hi = n
    while hi - lo > 1:      # errors[lo] > tolerance >= errors[hi]
        mid = (lo + hi) // 2
        errors[mid] = _march_error(renderer, camera, size, fog_size, mid, closed)
        if errors[mid] <= tolerance:
            hi = mid
        else:
            lo = mid
    return hi, errors[hi], errors


def _empty_fog_pass_ms(renderer, camera, size, fog_size, runs: int) -> float:
    """Median time of the fog pass with no design (f = 1): the depth fetch, the point's
    reconstruction and the texel write the closed form and the march both pay."""
    import time

    renderer.set_design(None)
    renderer.render(camera, size, RenderSettings(fog_size=fog_size))
    frame = renderer.frame
    values = renderer._frame_uniforms(frame)
    times = []
    for _ in range(runs + 1):
        renderer.ctx.finish()
        start = time.perf_counter()
        renderer._fog_pass(frame, values)
        renderer.ctx.finish()
        times.append((time.perf_counter() - start) * 1000.0)
    return float(statistics.median(times[1:]))


def family_terms(design) -> dict:
    """The enabled terms of ``design`` grouped by code family, with the labels of the operation counts
    (:func:`fogcore.shader.glsl_cost.family_counts`, such as ``sphere`` or ``polynomial 4/periodic``);
    constant terms, summed into one value of the texel, are ``constant``. Design order within a group."""
    from dataclasses import replace

    from ..shader.glsl_cost import family_counts

    groups = {}
    for term in design.terms:
        if not term.enabled:
            continue
        alone = replace(design, terms=(term,), animation=None)
        labels = [k for k in family_counts(alone) if not k.startswith("per texel")]
        groups.setdefault(labels[0] if labels else "constant", []).append(term)
    return groups


def family_fog_ms(renderer, design, camera, size, fog_size, rounds: int) -> dict:
    """Where the closed form's time goes, per code family: the fog pass (``profile_passes``, ms) of
    ``design`` and of each family's terms alone, interleaved, against two baselines: the same pass
    with no design (f = 1: the depth fetch, the point and the texel write) and a design of one
    constant term (that plus the texel's shared work: the view rules and the one ``exp``). A family's
    cost is its pass minus the one-constant pass, so the families' costs, the shared work and the
    empty pass add up to the whole design's pass (``sum_ms`` against ``all``'s ``fog_ms``)."""
    from dataclasses import replace

    groups = family_terms(design)
    settings = RenderSettings(fog_size=fog_size)
    one_constant = replace(design, terms=(constant_design().terms[0],), animation=None)
    cases = {"all": (design, camera, size, settings), "one constant": (one_constant, camera, size, settings)}
    for label, terms in groups.items():
        cases[label] = (replace(design, terms=tuple(terms), animation=None), camera, size, settings)
    kept, profiled = renderer.fog.KEEP_LIBRARIES, renderer.profile_passes
    renderer.fog.KEEP_LIBRARIES = len(cases) + 1     # every case stays compiled: the rounds only draw
    renderer.profile_passes = True
    try:
        timed = _interleaved(renderer, cases, rounds, 1)
        empty = _empty_fog_pass_ms(renderer, camera, size, fog_size, rounds)
    finally:
        renderer.fog.KEEP_LIBRARIES, renderer.profile_passes = kept, profiled
    shared = timed["one constant"]["fog_ms"]
    families = {label: {"terms": len(terms), "ms": timed[label]["fog_ms"] - shared}
                for label, terms in groups.items() if label != "constant"}
    return {"fog_size": list(fog_size), "empty_ms": empty, "shared_ms": shared - empty,
            "all": {"terms": sum(len(t) for t in groups.values()), "fog_ms": timed["all"]["fog_ms"]},
            "families": families, "sum_ms": shared + sum(v["ms"] for v in families.values())}


def measure_goals(scene, folder: Path, quick: bool = False, progress=None) -> dict:
    """The issue's four goals, measured interleaved in this process (see the module docstring)."""
    from .context import create_context, release_context
    from .renderer import FogRenderer

    say = progress or (lambda text: None)
    camera = scene.camera()
    names = ["none", "fig7"] + ([] if quick else ["mix16"])
    designs = load_designs(folder, names)
    ctx = create_context()
    r = FogRenderer(ctx)
    try:
        r.set_scene(scene)
        none = RenderSettings(method="pixel", view="scene")
        cases = {
            "none": (designs["none"], camera, IMAGE, none),
            "fig7 pixel": (designs["fig7"], camera, IMAGE, RenderSettings(method="pixel")),
            "fig7 texture 256x256": (designs["fig7"], camera, IMAGE, RenderSettings(fog_size=(256, 256))),
            "fig7 adaptive": (designs["fig7"], camera, IMAGE, RenderSettings(method="adaptive")),
            "fig7 adaptive lattice": (designs["fig7"], camera, IMAGE,
                                      RenderSettings(method="adaptive", adaptive_lattice="always")),
        }
        big = (1280, 720)
        if "mix16" in designs:
            cases["none 1280x720"] = (designs["none"], camera, big, none)
            for method, fog_size in GOAL_MIX16_SETTINGS:
                label = method if fog_size is None else f"texture {fog_size[0]}x{fog_size[1]}"
                cases[f"mix16 1280x720 {label}"] = (designs["mix16"], camera, big,
                                                    RenderSettings(method=method, fog_size=fog_size or (512, 512)))
        say("goals: frame times...")
        rounds, warmup = (3, 1) if quick else (9, 2)
        # frame times without profile_passes (it drains the GPU between passes), then pass times with it
        frames = _interleaved(r, cases, rounds, warmup)
        say("goals: adaptive against pixel...")
        adaptive_errors = {"fig7 800x600": adaptive_error(r, designs["fig7"], camera, IMAGE)}
        if "mix16" in designs:
            adaptive_errors["mix16 1280x720"] = adaptive_error(r, designs["mix16"], camera, big)
        say("goals: pass times...")
        # the passes of every frame above, drained after each one (profile_passes): where the time goes
        r.profile_passes = True
        profiled = _interleaved(r, cases, 3 if quick else 5, 1)
        marches = {}
        fog_size = (128, 128) if quick else GOAL_MARCH_FOG_SIZE
        for name in [n for n in names if n != "none"]:
            say(f"goals: march for {name}...")
            r.set_design(designs[name])
            n, err, errors = march_steps_for(r, camera, IMAGE, fog_size, limit=64 if quick else 1024)
            entry = {"fog_size": list(fog_size), "errors": {str(k): round(v, 6) for k, v in sorted(errors.items())}}
            if n is not None:
                mcases = {"closed": (designs[name], camera, IMAGE, RenderSettings(fog_size=fog_size)),
                          "march": (designs[name], camera, IMAGE, RenderSettings(method=f"march-{n}", fog_size=fog_size))}
                timed = _interleaved(r, mcases, 3 if quick else 7, 1)
                entry["empty_fog_ms"] = _empty_fog_pass_ms(r, camera, IMAGE, fog_size, 3 if quick else 7)
                r.set_design(designs[name])
                entry.update({"steps": n, "max_err": round(err, 6), "closed": timed["closed"], "march": timed["march"]})
            else:
                entry.update({"steps": None, "max_err": round(err, 6)})
            marches[name] = entry
        family_name = "fig7" if quick else "mix16"
        say(f"goals: the closed form per family ({family_name})...")
        families = {family_name: family_fog_ms(r, designs[family_name], camera, IMAGE, fog_size, 3 if quick else 9)}
    finally:
        r.release()
        release_context(ctx)
    return {"frames": frames, "passes": profiled, "adaptive_error": adaptive_errors, "marches": marches,
            "families": families}


def _record(scene_name, size, design, settings, ms, **extra) -> dict:
    fog_size = "full" if settings.fog_size == "full" or settings.method == "pixel" else list(settings.fog_size)
    rec = {"scene": scene_name, "size": list(size), "design": design, "method": settings.method,
           "fog_size": fog_size, "aa": bool(settings.aa), "fps": round(1000.0 / ms, 2) if ms > 0 else None,
           "ms": round(ms, 3)}
    rec.update(extra)
    return rec


def run(quick: bool = False, scene_path=None, progress=None, up: str | None = None) -> dict:
    """Measure on ``scene_path`` (its mesh's up axis ``up``, as ``--up``); returns
    ``{"renderer": GL_RENDERER, "records": [...]}``."""
    from ..scene import load_scene
    from .context import create_context, release_context, renderer_string
    from .renderer import FogRenderer

    folder = scenes_dir()
    scene_path = Path(scene_path) if scene_path else folder / "countryside.json"
    scene = load_scene(scene_path, up=up)
    scene_name = scene_path.stem
    camera = scene.camera()
    if quick:
        design_names = ["none", "constant", "fig7"]
        fog_sizes = [(256, 256), "full"]
        methods = [("texture", False), ("texture", True)]
        march_steps = (8,)
        large = []
        runs, warmup = 2, 1
    else:
        design_names = ["none", "constant", "fig7", "fig6", "fig8", "mix16"]
        fog_sizes = FOG_SIZES
        methods = METHODS
        march_steps = MARCH_STEPS
        large = LARGE_IMAGES
        runs, warmup = 5, 2
    designs = load_designs(folder, design_names)
    ctx = create_context()
    renderer = FogRenderer(ctx)
    records = []
    say = progress or (lambda text: None)
    try:
        renderer.set_scene(scene)
        for name, design in designs.items():
            renderer.set_design(design)
            say(f"{name}...")
            if design is None:
                for size in [IMAGE] + large:
                    s = RenderSettings(method="pixel", view="scene")
                    ms = time_frames(renderer, camera, size, s, runs, warmup)
                    rec = _record(scene_name, size, "none", s, ms)
                    rec["method"] = "none"
                    records.append(rec)
                continue
            for method, aa in methods:
                for fog_size in fog_sizes:
                    s = RenderSettings(method=method, fog_size=fog_size, aa=aa)
                    records.append(_record(scene_name, IMAGE, name, s, time_frames(renderer, camera, IMAGE, s, runs, warmup)))
            for size in [IMAGE] + large:
                for exact in ("pixel", "adaptive"):
                    s = RenderSettings(method=exact)
                    records.append(_record(scene_name, size, name, s,
                                           time_frames(renderer, camera, size, s, runs, warmup)))
            # marching against the closed form, same fog texture
            fog_size = MARCH_FOG_SIZE if not quick else (128, 128)
            closed = RenderSettings(method="texture", fog_size=fog_size)
            renderer.render(camera, IMAGE, closed)
            f_closed = renderer.read_aux()["fog_transmittance"].astype(np.float64)
            for n in march_steps:
                s = RenderSettings(method=f"march-{n}", fog_size=fog_size)
                ms = time_frames(renderer, camera, IMAGE, s, max(2, runs - 2), 1)
                f_march = renderer.read_aux()["fog_transmittance"].astype(np.float64)
                err = float(np.nanmax(np.abs(f_march - f_closed)))
                records.append(_record(scene_name, IMAGE, name, s, ms, max_err=round(err, 6)))
        gl_renderer = renderer_string(ctx)
    finally:
        renderer.release()
        release_context(ctx)
    goal_data = measure_goals(scene, folder, quick=quick, progress=say)
    from ..shader.glsl_cost import family_counts

    ops = {name: family_counts(design) for name, design in designs.items() if design is not None}
    return {"renderer": gl_renderer, "records": records, "goals": goal_data, "operations": ops}


def _find(records, **keys):
    for rec in records:
        if all(rec.get(k) == v for k, v in keys.items()):
            return rec
    return None


def table(result: dict) -> str:
    """The paper's Table 1 layout: rows design x method, columns fog sizes; fps (ms)."""
    records = result["records"]
    sizes = []
    for rec in records:
        if rec["method"] in ("texture", "vertex") and rec["fog_size"] not in sizes:
            sizes.append(rec["fog_size"])
    label = lambda fs: "full" if fs == "full" else f"{fs[0]}x{fs[1]}"
    lines = [f"GL renderer: {result['renderer']}", f"countryside {IMAGE[0]}x{IMAGE[1]}, fps (ms per frame), "
             "median of GPU-synchronised frames", ""]
    head = f"{'design':<20}{'method':<13}" + "".join(f"{label(s):>16}" for s in sizes)
    lines += [head, "-" * len(head)]
    designs = []
    for rec in records:
        if rec["design"] not in designs:
            designs.append(rec["design"])
    for design in designs:
        if design == "none":
            rec = _find(records, design="none", size=list(IMAGE))
            lines.append(f"{'no fog':<20}{'-':<13}{_cell(rec):>16}")
            continue
        for method, aa, tag in (("texture", False, "texture"), ("texture", True, "texture+aa"), ("vertex", False, "vertex")):
            cells = [_find(records, design=design, method=method, aa=aa, size=list(IMAGE), fog_size=s) for s in sizes]
            if any(cells):
                lines.append(f"{DESIGN_LABELS.get(design, design):<20}{tag:<13}" + "".join(f"{_cell(c):>16}" for c in cells))
        for exact in ("pixel", "adaptive"):
            rec = _find(records, design=design, method=exact, size=list(IMAGE))
            if rec:
                lines.append(f"{DESIGN_LABELS.get(design, design):<20}{exact:<13}{_cell(rec):>16}")
    lines.append("")
    larger = [rec for rec in records if rec["size"] != list(IMAGE) and rec["method"] in ("pixel", "adaptive", "none")]
    if larger:   # none in --quick: no heading over an empty table
        lines.append("pixel and adaptive methods at larger images, fps (ms):")
        for rec in larger:
            lines.append(f"  {rec['size'][0]}x{rec['size'][1]:<6} {DESIGN_LABELS.get(rec['design'], rec['design']):<20}"
                         f"{rec['method']:<10}{_cell(rec)}")
        lines.append("")
    lines.append("fixed-step march vs closed form (same fog texture), fps (ms), max |f - f_closed|:")
    for rec in records:
        if "max_err" in rec:
            closed = _find(records, design=rec["design"], method="texture", aa=False, size=list(IMAGE),
                           fog_size=rec["fog_size"])
            ref = f"  closed form {_cell(closed)}" if closed else ""
            lines.append(f"  {DESIGN_LABELS.get(rec['design'], rec['design']):<20}{rec['method']:<11}{_cell(rec):>16}"
                         f"  err {rec['max_err']:.4f}{ref}")
    lines.append("")
    lines.extend(goals(result))
    lines.extend(operations(result))
    return "\n".join(lines)


def operations(result: dict) -> list[str]:
    """The operation counts of each design's generated GLSL, per term of each code family
    (fogcore.shader.glsl_cost): transcendental calls, divisions, multiplies, additions, selects."""
    ops = result.get("operations")
    if not ops:
        return []
    out = ["", "operations per texel in the generated GLSL (per term; transc / div / mul / add / select):"]
    for design, families in ops.items():
        for label, entry in families.items():
            c = entry["per_term"]
            loop = " per tile piece" if c.get("loops") else ""
            out.append(f"  {DESIGN_LABELS.get(design, design):<18}{label:<34}x{entry['terms']:<3}"
                       f"{c['transcendental']:>4}{c['divisions']:>5}{c['multiplies']:>5}{c['additions']:>5}"
                       f"{c['selects']:>5}{loop}")
    return out


def _cell(rec) -> str:
    if not rec:
        return "-"
    return f"{rec['fps']:.1f} ({rec['ms']:.1f})"


def refined_text(fraction: float) -> str:
    """The adaptive method's refined share of its cells, or that it evaluated every pixel."""
    if fraction >= 1.0:
        return "every pixel exact (the lattice does not pay for this design)"
    return f"{fraction:.1%} of cells refined"


def goals(result: dict) -> list[str]:
    """The issue's goals on this machine, as ratios of frame times measured interleaved in one run."""
    data = result.get("goals")
    if not data:
        return ["goals: (not measured)"]
    frames = data["frames"]
    out = ["goals: (interleaved, median of rounds; no fog = scene pass + the final sRGB pass)"]
    none = frames["none"]["ms"]

    def line(label, key, goal):
        rec = frames.get(key)
        if not rec:
            return
        r = rec["ms"] / none
        detail = ", ".join(f"{k[:-3]} {v:.2f}" for k, v in rec.items() if k.endswith("_ms"))
        if "refined" in rec:
            detail += f"{', ' if detail else ''}{refined_text(rec['refined'])}"
        out.append(f"  {label:<34}{rec['ms']:6.2f} ms / {none:.2f} ms = {r:.2f}x  (goal <= {goal})  "
                   f"{'met' if r <= goal else 'MISSED'}" + (f"  [{detail}]" if detail else ""))

    line("1. pixel fig7 800x600 / no fog", "fig7 pixel", 2.0)
    line("2. texture 256 fig7 / no fog", "fig7 texture 256x256", 1.2)
    line("5. adaptive fig7 800x600 / no fog", "fig7 adaptive", 1.3)
    line("   (its lattice, adaptive_lattice always)", "fig7 adaptive lattice", 1.3)
    big_none_rec = frames.get("none 1280x720")
    if big_none_rec and "mix16 1280x720 adaptive" in frames:
        r = frames["mix16 1280x720 adaptive"]["ms"] / big_none_rec["ms"]
        out.append(f"  6. adaptive mix16 1280x720 / no fog    {r:.2f}x  (goal <= 1.6)  {'met' if r <= 1.6 else 'MISSED'}")
    for key, err in data.get("adaptive_error", {}).items():
        ok = err["final_levels"] <= 1 and err["transmittance_levels"] <= 1
        out.append(f"  7. adaptive vs pixel, {key}: final image {err['final_levels']} level(s), f (transmittance view) "
                   f"{err['transmittance_levels']} level(s) of 255, {refined_text(err['refined'])}  "
                   f"(goal within 1/255) {'met' if ok else 'MISSED'}")
    mix = [(k, v) for k, v in frames.items() if k.startswith("mix16")]
    if mix:
        big_none = frames.get("none 1280x720", {}).get("ms")
        out.append(f"  3. mix16 at 1280x720 (goal >= 30 fps; no fog {1000.0 / big_none:.1f} fps):" if big_none
                   else "  3. mix16 at 1280x720 (goal >= 30 fps):")
        for key, rec in mix:
            fps = 1000.0 / rec["ms"]
            goal = 45 if key.endswith("adaptive") else 30
            out.append(f"     {key[len('mix16 1280x720 '):]:<24}{fps:6.1f} fps ({rec['ms']:.1f} ms)  (goal >= {goal}) "
                       f"{'met' if fps >= goal else 'MISSED'}")
    for key, rec in data.get("passes", {}).items():
        detail = ", ".join(f"{k[:-3]} {v:.2f}" for k, v in rec.items() if k.endswith("_ms"))
        refined = f", {refined_text(rec['refined'])}" if "refined" in rec else ""
        out.append(f"     passes of {key}: {detail} ms{refined}")
    for name, m in data.get("marches", {}).items():
        fs = "x".join(str(v) for v in m["fog_size"])
        if m.get("steps") is None:
            out.append(f"  4. {name}: no march up to N = {max(int(k) for k in m['errors'])} reaches "
                       f"max err <= {GOAL_ERROR} (err {m['max_err']:.4f}): met")
            continue
        c, k = m["closed"], m["march"]
        fog_ratio = k.get("fog_ms", 0.0) / max(c.get("fog_ms", 0.0), 1e-6)
        frame_ratio = k["ms"] / c["ms"]
        out.append(f"  4. {name} fog {fs}: march-{m['steps']} (smallest N with max err {m['max_err']:.4f} <= "
                   f"{GOAL_ERROR}) vs closed form: fog pass {k.get('fog_ms', 0):.2f} / {c.get('fog_ms', 0):.2f} ms "
                   f"= {fog_ratio:.1f}x {'met' if fog_ratio >= 10 else 'MISSED'} (goal >= 10x); "
                   f"whole frame {k['ms']:.1f} / {c['ms']:.1f} ms = {frame_ratio:.1f}x")
        empty = m.get("empty_fog_ms")
        if empty is not None:
            km, cm = k.get("fog_ms", 0.0) - empty, c.get("fog_ms", 0.0) - empty
            # on a busy machine the pass with f = 1 can time above a real one: no ratio then
            ratio = (f"{km / cm:.1f}x" if km > 0 and cm > 0
                     else "not measured (the pass with f = 1 took as long: timing noise; run on an idle machine)")
            out.append(f"     fog arithmetic only (fog pass minus the same pass with f = 1, {empty:.2f} ms): "
                       f"{km:.2f} / {cm:.2f} ms = {ratio}")
    out.extend(family_lines(data.get("families", {})))
    return out


def family_lines(families: dict) -> list[str]:
    """The per-family cost of the closed form (:func:`family_fog_ms`), most expensive first."""
    out = []
    for name, fam in families.items():
        fs = "x".join(str(v) for v in fam["fog_size"])
        costs = fam["families"]
        total = sum(v["ms"] for v in costs.values())
        out.append(f"  where {name}'s closed form goes (fog pass {fs}; each family's terms alone, minus a design of one "
                   f"constant): empty pass {fam['empty_ms']:.2f} ms, shared (view rules, exp) {fam['shared_ms']:.2f} ms")
        for label, v in sorted(costs.items(), key=lambda kv: -kv[1]["ms"]):
            share = v["ms"] / total if total > 0 else 0.0
            out.append(f"     {label:<30}x{v['terms']:<3}{v['ms']:7.2f} ms  {v['ms'] / v['terms']:6.2f} per term  {share:4.0%}")
        out.append(f"     empty + shared + families = {fam['sum_ms']:.2f} ms; the whole design's pass {fam['all']['fog_ms']:.2f} ms")
    return out


def main(json_path=None, quick: bool = False, scene_path=None, up: str | None = None) -> dict:
    import sys

    result = run(quick=quick, scene_path=scene_path, up=up,
                 progress=lambda s: print(s, file=sys.stderr, flush=True))
    print(table(result))
    if json_path:
        Path(json_path).write_text(json.dumps(result, indent=1) + "\n", encoding="utf-8")
    return result
