"""``fogdesign bench``: the paper's Table 1 (frames per second by fog texture size) on this machine.

The countryside scene at 800x600; fog texture sizes 512x512, 512x256, 256x256, 256x128,
128x128 and full; methods texture, texture + aa (the paper's antialiasing), vertex (its
buffer method) and pixel; designs constant, fig 7 polynomials, fig 6 cosines, fig 8
point potentials and mix16 (16 terms of every type), and the scene without fog ("none").
Also the pixel method at 1280x720 and 1920x1080, and fixed-step marches (march-8/32/128)
with their largest error against the closed form over the frame.

Each record is the median of several GPU-synchronised frames after warm-up frames.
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


def _record(scene_name, size, design, settings, ms, **extra) -> dict:
    fog_size = "full" if settings.fog_size == "full" or settings.method == "pixel" else list(settings.fog_size)
    rec = {"scene": scene_name, "size": list(size), "design": design, "method": settings.method,
           "fog_size": fog_size, "aa": bool(settings.aa), "fps": round(1000.0 / ms, 2) if ms > 0 else None,
           "ms": round(ms, 3)}
    rec.update(extra)
    return rec


def run(quick: bool = False, scene_path=None, progress=None) -> dict:
    """Measure; returns ``{"renderer": GL_RENDERER, "records": [...]}``."""
    from ..scene import load_scene
    from .context import create_context, renderer_string
    from .renderer import FogRenderer

    folder = scenes_dir()
    scene_path = Path(scene_path) if scene_path else folder / "countryside.json"
    scene = load_scene(scene_path)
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
                s = RenderSettings(method="pixel")
                records.append(_record(scene_name, size, name, s, time_frames(renderer, camera, size, s, runs, warmup)))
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
        ctx.release()
    return {"renderer": gl_renderer, "records": records}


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
        rec = _find(records, design=design, method="pixel", size=list(IMAGE))
        if rec:
            lines.append(f"{DESIGN_LABELS.get(design, design):<20}{'pixel':<13}{_cell(rec):>16}")
    lines.append("")
    lines.append("pixel method at larger images, fps (ms):")
    for rec in records:
        if rec["size"] != list(IMAGE) and rec["method"] in ("pixel", "none"):
            lines.append(f"  {rec['size'][0]}x{rec['size'][1]:<6} {DESIGN_LABELS.get(rec['design'], rec['design']):<20}{_cell(rec)}")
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
    return "\n".join(lines)


def _cell(rec) -> str:
    if not rec:
        return "-"
    return f"{rec['fps']:.1f} ({rec['ms']:.1f})"


def goals(result: dict) -> list[str]:
    """The issue's goals on this machine, as ratios of the measured frame times."""
    records = result["records"]
    out = ["goals:"]
    none = _find(records, design="none", size=list(IMAGE))
    pix = _find(records, design="fig7", method="pixel", size=list(IMAGE))
    tex = _find(records, design="fig7", method="texture", aa=False, size=list(IMAGE), fog_size=[256, 256])
    if none and pix:
        r = pix["ms"] / none["ms"]
        out.append(f"  pixel fig7 800x600 / no fog   = {r:.2f}x  (goal <= 2)    {'met' if r <= 2 else 'MISSED'}")
    if none and tex:
        r = tex["ms"] / none["ms"]
        out.append(f"  texture 256 fig7 / no fog     = {r:.2f}x  (goal <= 1.2)  {'met' if r <= 1.2 else 'MISSED'}")
    mix = _find(records, design="mix16", method="pixel", size=[1280, 720])
    if mix:
        out.append(f"  mix16 pixel 1280x720          = {mix['fps']:.1f} fps (goal >= 30) {'met' if mix['fps'] >= 30 else 'MISSED'}")
    # marching vs closed form: compare the fog's own cost (frame minus the fogless frame), since
    # the scene pass is common to both and would cap any frame-time ratio
    base = none["ms"] if none else 0.0
    for design in dict.fromkeys(r["design"] for r in records if "max_err" in r):
        marches = [r for r in records if r["design"] == design and "max_err" in r]
        closed = _find(records, design=design, method="texture", aa=False, size=list(IMAGE),
                       fog_size=marches[0]["fog_size"])
        if not closed:
            continue
        c_cost = max(closed["ms"] - base, 1e-3)
        ok = [r for r in marches if r["max_err"] <= 0.01]
        if ok:
            best = min(ok, key=lambda r: r["ms"])
            ratio = max(best["ms"] - base, 0.0) / c_cost
            out.append(f"  {design}: {best['method']} (err {best['max_err']:.4f} <= 0.01) fog cost "
                       f"{best['ms'] - base:.1f} ms vs closed form {c_cost:.1f} ms: {ratio:.1f}x "
                       f"{'met' if ratio >= 10 else 'MISSED'} (goal >= 10x)")
        else:
            worst = max(marches, key=lambda r: int(r["method"].split("-")[1]))
            out.append(f"  {design}: no march reaches err <= 0.01 ({worst['method']}: {worst['max_err']:.4f}): met")
    return out


def main(json_path=None, quick: bool = False, scene_path=None) -> dict:
    import sys

    result = run(quick=quick, scene_path=scene_path, progress=lambda s: print(s, file=sys.stderr, flush=True))
    print(table(result))
    if json_path:
        Path(json_path).write_text(json.dumps(result, indent=1) + "\n", encoding="utf-8")
    return result
