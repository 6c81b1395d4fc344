"""A design far from the origin (georeferenced, 5e6 out) exported as shader code with ``--origin``: evaluated in
the real runtimes (GLSL on the GL driver, WGSL on wgpu, HLSL compiled by glslang and run on wgpu) at x - origin it
is the numpy model at x, within the exports' tolerance (tau 2e-3 relative, f 2e-3, test_shader_exports). Without
it the functions get world positions in float32, which step by 0.5 there, and the design's constants round as
much (5000000.9 is 5000001 in float32): f came out off by 1.9e-3 to 3.7e-3, over ten thousand times the local
frame's 1.5e-7, on the same float32 inputs."""
from __future__ import annotations

import json
import subprocess
import sys

import moderngl
import numpy as np
import pytest
import trimesh

import harness
from designs import DESIGNS, ROOT, segments
from fogcore.export import shader_source
from fogcore.export.local_frame import local_design, unmovable_tracks
from test_shader_exports import F_ABS, GLSL_PROBE, TAU_REL

FAR = np.array((5e6 + 0.3, 300.0, -4e6 - 0.2))
"""Where each design is moved to: its world origin goes there."""
ORIGIN = np.array((5e6, 301.0, -4e6))
"""The point the exports are given (the one local_origin gives a scene round FAR, test_far_from_origin)."""
WORDS = ("the fog takes positions relative to the world point (5000000, 301, -4000000) (scene units): subtract it "
         "from the eye and every p, in float64, before they become float32")
NAMES = sorted(n for n, d in DESIGNS.items() if not unmovable_tracks(d))
WORSE = 1000.0
"""How many times the local frame's largest f error the world coordinates' must be, to show the option matters."""


@pytest.fixture(scope="module")
def gl():
    context = moderngl.create_standalone_context(backend="egl")
    yield context
    context.release()


def far_case(name: str):
    """(the design moved out to FAR, eyes, ends, times, tau, f): float32-exact world segments round FAR, tau and f
    by the numpy model (float64) at those world points."""
    design = local_design(DESIGNS[name], -FAR)
    eyes, ends, times = segments(192, 11, FAR)
    tau, f = np.empty(len(eyes)), np.empty(len(eyes))
    for t in np.unique(times):
        at = times == t
        tau[at] = design.optical_depth(eyes[at], ends[at], t)
        f[at] = design.transmittance(eyes[at], ends[at], t)
    return design, eyes, ends, times, tau, f


def run(language: str, text: str, eyes, ends, times, gl) -> np.ndarray:
    """tau, f, K per segment (harness) of ``text`` in ``language``'s runtime."""
    if language == "glsl":
        return harness.run_glsl(gl, text, eyes, ends, times)
    if language == "wgsl":
        return harness.run_wgsl(text, eyes, ends, times)
    return harness.run_spirv(harness.hlsl_to_spirv(text), eyes, ends, times)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("language", ["glsl", "wgsl", "hlsl"])
def test_a_far_design_in_a_local_frame_matches_numpy_and_world_coordinates_do_not(request, language, name):
    """(Every GLSL case runs first, as in test_shader_exports: Mesa's GL compiled nothing once wgpu's device was
    made in the process.)"""
    design, eyes, ends, times, tau, f = far_case(name)
    gl = request.getfixturevalue("gl") if language == "glsl" else None
    local = run(language, shader_source.emit(design, language, origin=ORIGIN), eyes - ORIGIN, ends - ORIGIN, times, gl)
    world = run(language, shader_source.emit(design, language), eyes, ends, times, gl)
    local_f, world_f = (np.abs(result[:, 1] - f).max() for result in (local, world))
    tau_err = (np.abs(local[:, 0] - tau) / np.maximum(np.abs(tau), 1e-3)).max()
    print(f"\n{language} {name}: f error {local_f:.1e} in the local frame, {world_f:.1e} in world coordinates")
    assert local_f <= F_ABS and tau_err <= TAU_REL, f"local frame: f off by {local_f:.2e}, tau by {tau_err:.2e}"
    assert world_f >= WORSE * max(local_f, 1e-7), f"world coordinates were as good: {world_f:.2e} vs {local_f:.2e}"


def test_the_godot_files_in_a_local_frame_pass_glslang():
    """Syntax only, as test_shader_exports does for the plain export (its constants are the GLSL export's)."""
    design = local_design(DESIGNS["full"], -FAR)
    text = shader_source.emit(design, "godot", origin=ORIGIN)
    status, messages, _ = harness.glslang("#version 300 es\nprecision highp float;\n" + text + GLSL_PROBE, ".frag",
                                          "-S", "frag")
    assert status == 0, messages


def test_the_world_origin_or_no_origin_is_the_plain_export():
    for language in ("glsl", "hlsl", "wgsl", "godot"):
        plain = shader_source.emit(DESIGNS["full"], language)
        assert shader_source.emit(DESIGNS["full"], language, origin=(0.0, 0.0, 0.0)) == plain
        assert "Local frame" not in plain and "Positions are world points;" in plain


def cli(*args):
    return subprocess.run([sys.executable, "-m", "fogcore.cli", "export", *map(str, args)], capture_output=True,
                          text=True, cwd=ROOT)


def far_files(tmp_path):
    """A design moved out to FAR (``far.json``) and a 2-unit box 1 above FAR (``site.glb``, test_far_from_origin's
    ball's place: its local origin is ORIGIN), in ``tmp_path``."""
    from fogcore import io

    (tmp_path / "far.json").write_text(json.dumps(io.to_dict(local_design(DESIGNS["fig10-bridge-wind"], -FAR))))
    box = trimesh.creation.box((2.0, 2.0, 2.0))
    box.apply_translation(FAR + (0.0, 1.0, 0.0))
    box.export(tmp_path / "site.glb")
    return tmp_path / "far.json", tmp_path / "site.glb"


def test_the_command_names_the_point_in_its_line_and_header_and_auto_takes_the_scenes(tmp_path):
    from fogcore import io

    design_path, site = far_files(tmp_path)
    design = io.load(design_path)
    for fmt, name in (("glsl", "fog.glsl"), ("wgsl", "fog.wgsl"), ("hlsl", "fog.hlsl"), ("godot", "fog.gdshader")):
        plain = cli(fmt, design_path, "--out", tmp_path / f"plain-{name}")
        assert plain.returncode == 0 and plain.stdout.strip() == f"{fmt}: wrote {tmp_path / f'plain-{name}'}" + (
            f", {tmp_path / f'plain-{name}'}".replace(".gdshader", ".gdshaderinc") if fmt == "godot" else "")
        for origin in (["--origin", "5000000,301,-4000000"], ["--origin", "auto", "--scene", site]):
            out = tmp_path / name
            result = cli(fmt, design_path, "--out", out, *origin)
            assert result.returncode == 0, result.stderr
            assert result.stdout.strip().endswith(f"; {WORDS}") and result.stdout.count("\n") == 1
            text = out.with_suffix(".gdshaderinc" if fmt == "godot" else out.suffix).read_text()
            assert text == shader_source.emit(design, fmt, str(design_path), origin=ORIGIN)
            assert f"// Local frame: {WORDS[:80]}" in text.splitlines()[1]
    assert (tmp_path / "plain-fog.glsl").read_text() == shader_source.emit(design, "glsl", str(design_path))


@pytest.mark.parametrize("flags, words", [
    (["--origin", "1,2"], "--origin '1,2': give three numbers X,Y,Z in scene units, e.g. --origin=5000000,301,-4000000"),
    (["--origin", "1,2,nan"], "--origin '1,2,nan': give three numbers"),
    (["--origin", "auto"], "--origin auto: takes the point of a scene's local frame; give --scene SCENE with it"),
    (["--origin", "1,2,3", "--scene", "site.glb"], "--scene 'site.glb': only --origin auto reads a scene"),
    (["--scene", "site.glb"], "--scene 'site.glb': only --origin auto reads a scene"),
    (["--origin", "auto", "--scene", "missing.glb"], "missing.glb"),
])
def test_bad_origin_flags_are_one_line_and_write_nothing(tmp_path, flags, words):
    far_files(tmp_path)
    result = cli("glsl", tmp_path / "far.json", "--out", tmp_path / "fog.glsl",
                 *(str(tmp_path / f) if f.endswith(".glb") else f for f in flags))
    assert result.returncode in (1, 2) and result.stderr.count("\n") == 1, result.stderr
    assert words.replace("'site.glb'", repr(str(tmp_path / "site.glb"))) in result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "fog.glsl").exists()


def test_a_design_whose_tracks_a_local_frame_cannot_carry_is_refused_in_one_line(tmp_path):
    """every_family animates a cosine's wavelength: its layers turn about the world origin (test_far_from_origin)."""
    from fogcore import io

    assert unmovable_tracks(DESIGNS["every_family"]) == ["/terms/1/wavelength"]
    (tmp_path / "layers.json").write_text(json.dumps(io.to_dict(DESIGNS["every_family"])))
    result = cli("wgsl", tmp_path / "layers.json", "--out", tmp_path / "fog.wgsl", "--origin", "5000000,301,-4000000")
    assert result.returncode == 1 and result.stderr.count("\n") == 1
    assert ("layers.json: its track /terms/1/wavelength turns layers anchored at the world origin, which a local "
            "frame cannot carry; export it without --origin") in result.stderr
    assert not (tmp_path / "fog.wgsl").exists()
