"""Where the time goes for a 2- or 3-axis polynomial as its degree grows (the format allows 16 per axis).

For 2 and 3 axes at degrees 4, 8, 12, 16 per axis, tiling periodic and none, one polynomial term
over the bundled countryside scene, it prints: the shader generation in Python (ms), the GLSL
library's size (characters), the program link (``ctx.program``, s) and the first frame at 64x48
(s: llvmpipe compiles the shader with LLVM at the first draw, not at the link), the median frame
at ``--size`` (default 160x120) of two after it (ms, ``FogRenderer.last_frame_ms``), and the numpy reference
(``FogDesign.optical_depth``) over 10^4 random segments up to 250 units long (s). Run:

    PYTHONPATH=. xvfb-run -a python benchmarks/polynomial_degree.py [--unrolled 8] [--axes 2 3] [--degrees 4 8 12 16] [--size 160x120]

``--unrolled N`` also measures the code before the fix up to degree N per axis (every polynomial
as one unrolled power-basis Horner expression; its first frame takes minutes from degree 12 on 3 axes).
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")   # else a first frame is a cache hit, not a compile
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import fogcore  # noqa: E402
from fogcore.families import polynomial  # noqa: E402
from fogcore.render import FogRenderer, RenderSettings  # noqa: E402
from fogcore.render.context import create_context, release_context  # noqa: E402
from fogcore.scene import load_scene  # noqa: E402
from fogcore.shader import glsl  # noqa: E402
from fogcore.shader.description import GPU_MAX_TILE_STEPS, ShaderDescription, structure_key  # noqa: E402

DEGREES = (4, 8, 12, 16)
RAYS = 10_000
FIXED_RULE = polynomial.bernstein_rows


def design(axes: int, degree: int, tiling: str):
    """One polynomial term of random control values, tiles 30-60 m across, over the countryside."""
    rng = np.random.default_rng(degree * 10 + axes)
    term = {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 0.2, 1], [0.3, 1, 0]][:axes],
            "half_width": [15.0, 25.0, 12.0][:axes], "offset": [0.0] * axes,
            "control": rng.uniform(0.0, 1.0, (degree + 1,) * axes).tolist(), "tiling": tiling}
    return fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": [term], "max_distance": 2000.0})


def rays(n: int):
    rng = np.random.default_rng(7)
    origins = rng.uniform(-20.0, 20.0, (n, 3))
    directions = rng.normal(size=(n, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return origins, origins + directions * 250.0 * rng.uniform(0.0, 1.0, (n, 1))


def measure(ctx, scene, d, size) -> dict:
    start = time.perf_counter()
    shader = glsl.FogShader(ShaderDescription.for_key(structure_key(d, GPU_MAX_TILE_STEPS)))
    generate = time.perf_counter() - start
    renderer = FogRenderer(ctx)
    renderer.set_scene(scene)
    renderer.set_design(d)
    camera = scene.camera()
    settings = RenderSettings(fog_size="full")
    start = time.perf_counter()
    renderer.render(camera, (64, 48), settings)
    ctx.finish()
    first = time.perf_counter() - start
    frames = []
    for _ in range(3):
        renderer.render(camera, size, settings)
        frames.append(renderer.last_frame_ms)
    renderer.release()
    origins, ends = rays(RAYS)
    start = time.perf_counter()
    d.optical_depth(origins, ends)
    numpy_s = time.perf_counter() - start
    return {"generate_ms": 1e3 * generate, "chars": len(shader.source), "first_s": first,
            "frame_ms": statistics.median(frames[1:]), "numpy_s": numpy_s}


def link_seconds(ctx, d) -> float:
    """ctx.program of the library in a minimal fragment shader (llvmpipe: the GLSL front end only)."""
    source = glsl.FogShader.from_design(d).source
    vertex = "#version 330 core\nin vec2 pos;\nvoid main() { gl_Position = vec4(pos, 0.0, 1.0); }\n"
    fragment = ("#version 330 core\n" + source + "\nout vec4 colour;\nvoid main() {\n"
                "    colour = vec4(fog_optical_depth(vec3(0.0), gl_FragCoord.xyz), 0.0, 0.0, 1.0);\n}\n")
    start = time.perf_counter()
    program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    seconds = time.perf_counter() - start
    program.release()
    return seconds


def unrolled(on: bool) -> None:
    """Switch every polynomial to the unrolled power-basis form (the code before the fix) or back."""
    rule = (lambda shape: False) if on else FIXED_RULE
    polynomial.bernstein_rows = glsl.bernstein_rows = rule
    polynomial._coefficients.cache_clear()
    glsl._shader_for_key.cache_clear()
    ShaderDescription.for_key.cache_clear()      # its layout (rows per term) follows the rule


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--unrolled", type=int, default=0, metavar="N",
                        help="also measure the unrolled form up to degree N per axis (default: not)")
    parser.add_argument("--axes", type=int, nargs="+", default=[2, 3], choices=[2, 3])
    parser.add_argument("--degrees", type=int, nargs="+", default=list(DEGREES))
    parser.add_argument("--size", default="160x120", metavar="WxH", help="frame size (default 160x120)")
    args = parser.parse_args()
    size = tuple(int(v) for v in args.size.split("x"))
    ctx = create_context()
    scene = load_scene(ROOT / "scenes" / "countryside.json")
    print(f"{'form':9} {'axes':>4} {'degree':>6} {'tiling':9} {'values':>6} {'gen ms':>7} {'chars':>7} "
          f"{'link s':>7} {'1st frame s':>11} {'frame ms':>9} {'numpy s':>8}", flush=True)
    forms = [("loops", False)] + ([("unrolled", True)] if args.unrolled else [])
    for form, on in forms:
        unrolled(on)
        for axes in args.axes:
            for degree in args.degrees:
                if on and degree > args.unrolled:
                    continue
                for tiling in ("periodic", "none"):
                    d = design(axes, degree, tiling)
                    link = link_seconds(ctx, d)
                    m = measure(ctx, scene, d, size)
                    form_here = form if polynomial.bernstein_rows((degree + 1,) * axes) or on else "unrolled"
                    print(f"{form_here:9} {axes:4} {degree:6} {tiling:9} {(degree + 1) ** axes:6} "
                          f"{m['generate_ms']:7.1f} {m['chars']:7} {link:7.2f} {m['first_s']:11.2f} "
                          f"{m['frame_ms']:9.1f} {m['numpy_s']:8.2f}", flush=True)
    unrolled(False)
    release_context(ctx)


if __name__ == "__main__":
    main()
