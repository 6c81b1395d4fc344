"""Each shader export (glsl, hlsl, wgsl, godot) compiled by its own compiler and run on random
segments against the numpy model: tau within 2e-3 relative, f within 2e-3 absolute (issue 8)."""
from __future__ import annotations

import subprocess
import sys

import moderngl
import numpy as np
import pytest

import harness
from designs import DESIGNS, ROOT, reference
from fogcore.export import shader_source
from fogcore.export.shader_cli import godot_fog_shader

NAMES = sorted(DESIGNS)
TAU_REL = 2e-3
F_ABS = 2e-3

GLSL_PROBE = ("out vec4 probe;\nvoid main() {\n    probe = vec4(fog_apply(vec3(0.5), vec3(0.0), vec3(1.0, 2.0, 3.0), 1.5,"
              " vec3(0.0, 1.0, 0.0)), fog_density(vec3(1.0), 2.0) + fog_optical_depth(vec3(0.0), vec3(1.0), 0.0)"
              " + fog_color(vec3(1.0), vec3(0.0, 1.0, 0.0)).x);\n}\n")


@pytest.fixture(scope="module")
def gl():
    context = moderngl.create_standalone_context(backend="egl")
    yield context
    context.release()


def check(name, result):
    _, _, _, tau, f, k = reference(name)
    tau_err = np.abs(result[:, 0] - tau) / np.maximum(np.abs(tau), 1e-3)
    assert tau_err.max() <= TAU_REL, f"{name}: tau relative error {tau_err.max():.2e} at segment {tau_err.argmax()}"
    assert np.abs(result[:, 1] - f).max() <= F_ABS, f"{name}: f error {np.abs(result[:, 1] - f).max():.2e}"
    k_err = np.abs(result[:, 2] - k) / np.maximum(np.abs(k), 1e-4)
    assert k_err.max() <= TAU_REL, f"{name}: density relative error {k_err.max():.2e}"


@pytest.mark.parametrize("name", NAMES)
def test_glsl_export_compiles_as_glsl_330_and_as_glsl_es_300_in_glslang(name):
    text = shader_source.emit(DESIGNS[name], "glsl")
    for version in ("#version 330\n", "#version 300 es\nprecision highp float;\n"):
        status, messages, _ = harness.glslang(version + text + GLSL_PROBE, ".frag", "-S", "frag")
        assert status == 0, messages


@pytest.mark.parametrize("name", NAMES)
def test_glsl_export_on_the_gl_driver_matches_numpy(gl, name):
    eyes, ends, times, *_ = reference(name)
    check(name, harness.run_glsl(gl, shader_source.emit(DESIGNS[name], "glsl"), eyes, ends, times))


@pytest.mark.parametrize("name", NAMES)
def test_wgsl_export_on_wgpu_lavapipe_matches_numpy(name):
    eyes, ends, times, *_ = reference(name)
    check(name, harness.run_wgsl(shader_source.emit(DESIGNS[name], "wgsl"), eyes, ends, times))


@pytest.mark.parametrize("name", NAMES)
def test_hlsl_export_compiled_by_glslang_runs_on_wgpu_and_matches_numpy(name):
    eyes, ends, times, *_ = reference(name)
    spirv = harness.hlsl_to_spirv(shader_source.emit(DESIGNS[name], "hlsl"))
    check(name, harness.run_spirv(spirv, eyes, ends, times))


@pytest.mark.parametrize("name", ["full", "every_family", "fig10-bridge-wind"])
def test_fog_apply_blends_with_the_fog_colour_and_glow_as_numpy(name):
    """C = f C + (1 - f) C_fog(u) with in-scattering towards the sun and the fog colour's tracks at t."""
    eyes, ends, times, _, f, _ = reference(name)
    design = DESIGNS[name]
    assert harness.WGSL_APPLY_MAIN != harness.WGSL_MAIN
    result = harness.run_wgsl(shader_source.emit(design, "wgsl"), eyes, ends, times, harness.WGSL_APPLY_MAIN)
    expected = np.empty((len(eyes), 3))
    for i in range(len(eyes)):
        delta = ends[i] - eyes[i]
        u = delta / max(np.linalg.norm(delta), 1e-30)
        expected[i] = design.at(times[i]).blend([harness.APPLY_COLOR], [f[i]], [u], harness.APPLY_SUN)[0]
    moving = np.linalg.norm(ends - eyes, axis=1) > 0
    assert np.abs(result[moving, :3] - expected[moving]).max() <= F_ABS


def test_two_designs_with_two_prefixes_live_in_one_wgsl_module():
    a, b = "every_family", "fig10-bridge-wind"
    text = (shader_source.emit(DESIGNS[a], "wgsl", prefix="fog_") + shader_source.emit(DESIGNS[b], "wgsl", prefix="mist_"))
    eyes, ends, times, *_ = reference(b)
    wrapped = text + "\n".join(f"fn fog_{f}(e: vec3<f32>, p: vec3<f32>, t: f32) -> f32 {{ return mist_{f}(e, p, t); }}"
                               for f in ("optical_depth", "transmittance"))
    wrapped = wrapped.replace("fn fog_optical_depth(eye", "fn unused_a(eye").replace(
        "fn fog_transmittance(eye", "fn unused_b(eye").replace("fn fog_density(p", "fn unused_c(p")
    wrapped += "\nfn fog_density(p: vec3<f32>, t: f32) -> f32 { return mist_density(p, t); }\n"
    check(b, harness.run_wgsl(wrapped, eyes, ends, times))


def test_godot_include_and_fog_shader_pass_glslang_with_godots_builtins_declared():
    """Syntax check only (no Godot 4 fog-shader compiler runs here, see the README's export section):
    the .gdshaderinc as GLSL ES 3.00, and the fog shader with Godot's fog built-ins declared."""
    text = shader_source.emit(DESIGNS["full"], "godot")
    status, messages, _ = harness.glslang("#version 300 es\nprecision highp float;\n" + text + GLSL_PROBE, ".frag", "-S", "frag")
    assert status == 0, messages
    fog = godot_fog_shader(text, "fog_")
    assert fog.startswith("shader_type fog;\n") and "void fog() {" in fog
    shim = ("#version 300 es\nprecision highp float;\nfloat DENSITY; vec3 ALBEDO; uniform vec3 WORLD_POSITION;"
            " uniform float TIME;\nout vec4 probe;\n")
    body = fog.replace("shader_type fog;", "").replace("void fog() {", "void main() {\n    probe = vec4(0.0);")
    status, messages, _ = harness.glslang(shim + body.replace("    ALBEDO = ", "    probe.x = DENSITY; ALBEDO = "),
                                          ".frag", "-S", "frag")
    assert status == 0, messages


def test_the_header_names_the_design_the_file_and_what_is_not_carried():
    text = shader_source.emit(DESIGNS["full"], "hlsl", "scenes/full.json")
    head = text[:text.index("\n\n")]
    assert "'everything'" in head and "scenes/full.json" in head and "Not carried" in head and "Unity" in head
    assert all(line.startswith("//") for line in head.splitlines())


@pytest.mark.parametrize("language", sorted(shader_source.LANGUAGES))
def test_with_a_prefix_the_header_names_the_renamed_functions_only(language):
    """`--prefix mist`: the header's how-to-call and not-carried lines name mist_apply, mist_color (and
    HLSL's mist_apply_float), never a fog_ function the file does not define."""
    text = shader_source.emit(DESIGNS["full"], language, "scenes/full.json", prefix="mist_")
    head = text[:text.index("\n\n")]
    assert "fog_" not in text
    assert "mist_apply(" in head and "mist_color(view_dir, sun_dir) has no time argument" in head


def test_the_wind_keys_and_tracks_are_inside_the_functions():
    """Moving the time moves the fog in the exported functions as in numpy (the checks above use
    one random time per segment; here one segment at many times, to see the time matter)."""
    name = "every_family"
    design = DESIGNS[name]
    times = np.linspace(-3, 14, 64)
    eyes = np.tile([[1.0, 3.0, -2.0]], (64, 1))
    ends = np.tile([[30.0, 8.0, 20.0]], (64, 1))
    result = harness.run_wgsl(shader_source.emit(design, "wgsl"), eyes, ends, times)
    tau = np.array([design.optical_depth(eyes[0], ends[0], t)[0] for t in times])
    assert np.ptp(tau) > 0.1 * np.abs(tau).mean()
    assert np.allclose(result[:, 0], tau, rtol=TAU_REL, atol=0)


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "fogcore.cli", "export", *args], capture_output=True, text=True)


def test_cli_help_lists_the_shader_formats():
    out = run_cli("--help").stdout
    for fmt in ("glsl", "hlsl", "wgsl", "godot"):
        assert f"  {fmt} " in out


def test_cli_writes_the_files_and_refuses_bad_input_leaving_nothing(tmp_path):
    design = str(ROOT / "scenes" / "fig10-bridge-wind.json")
    run = run_cli("godot", design, "--out", str(tmp_path / "fog.gdshader"), "--prefix", "bridge")
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fog.gdshader", "fog.gdshaderinc"]
    assert "bridge_density(WORLD_POSITION, TIME)" in (tmp_path / "fog.gdshader").read_text()
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "fogdesign", "version": 1, "terms": [{"type": "point", "weight": 1}]}')
    run = run_cli("glsl", str(bad), "--out", str(tmp_path / "x.glsl"))
    assert run.returncode == 1 and "bad.json: /terms/0/center" in run.stderr and "Traceback" not in run.stderr
    run = run_cli("wgsl", design, "--out", str(tmp_path / "missing" / "x.wgsl"))
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and "--out" in run.stderr
    run = run_cli("hlsl", design, "--out", str(tmp_path / "x.hlsl"), "--prefix", "1bad")
    assert run.returncode == 2 and "--prefix" in run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.json", "fog.gdshader", "fog.gdshaderinc"]


def test_a_track_the_export_cannot_carry_is_one_line_exit_1(tmp_path):
    import json

    from designs import FULL

    doc = json.loads(json.dumps(FULL))
    doc["animation"]["tracks"].append({"target": "/sky_distance", "keys": [{"t": 0, "value": 100.0}]})
    path = tmp_path / "windy.json"
    path.write_text(json.dumps(doc))
    run = run_cli("glsl", str(path), "--out", str(tmp_path / "x.glsl"))
    assert run.returncode == 1 and "track /sky_distance" in run.stderr and run.stderr.count("\n") == 1
    assert "(remove the track; the field then keeps the value the design file gives it)" in run.stderr
    assert not (tmp_path / "x.glsl").exists()


@pytest.mark.parametrize("umask", [0o022, 0o027])
def test_the_files_get_the_permissions_any_new_file_gets(tmp_path, umask):
    """The shader files came out 0600 (``mkstemp``'s mode, kept by the rename), so a web server or a
    teammate could not read ``fog.glsl`` while the three.js page's copy beside it was 0644. Now they
    have the mode ``open()`` would give under the umask, as the volumes, the frames and the designs do."""
    design = str(ROOT / "scenes" / "fig10-bridge-wind.json")
    code = f"import os, sys; os.umask({umask:#o}); from fogcore.cli import main; sys.exit(main(sys.argv[1:]))"
    for fmt, name in (("glsl", "f.glsl"), ("hlsl", "f.hlsl"), ("wgsl", "f.wgsl"), ("godot", "f.gdshader")):
        run = subprocess.run([sys.executable, "-c", code, "export", fmt, design, "--out", str(tmp_path / name)],
                             capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
    modes = {p.name: p.stat().st_mode & 0o777 for p in tmp_path.iterdir()}
    assert modes == dict.fromkeys(["f.glsl", "f.hlsl", "f.wgsl", "f.gdshader", "f.gdshaderinc"], 0o666 & ~umask)


@pytest.mark.parametrize("fmt, name, wanted", [
    ("godot", "fog.gdshaderinc", "that is the name of the include written beside the shader; give the "
                                 "shader's name, ending in .gdshader, e.g. fog.gdshader"),
    ("glsl", "fog.wgsl", ".wgsl is the wgsl export's suffix, this writes glsl; give a name ending in .glsl"),
    ("hlsl", "fog.gdshaderinc", ".gdshaderinc is the godot export's suffix, this writes hlsl"),
    ("wgsl", "fog.GLSL", ".glsl is the glsl export's suffix, this writes wgsl"),
])
def test_an_out_named_for_another_language_is_refused(tmp_path, fmt, name, wanted):
    """``export godot --out fog.gdshaderinc`` wrote the functions alone under that name (the fog shader and the
    include it is named from were one path, the second text won) and said it wrote one file; ``export glsl
    --out fog.wgsl`` wrote GLSL named WGSL. Both are a bad flag now: exit 2, one line, nothing written. Other
    names are the user's (``fog.frag``, ``fog.godot``)."""
    design = str(ROOT / "scenes" / "fig10-bridge-wind.json")
    run = run_cli(fmt, design, "--out", str(tmp_path / name))
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert run.stderr.startswith(f"fogdesign: --out {str(tmp_path / name)!r}: {wanted}"), run.stderr
    assert list(tmp_path.iterdir()) == []


def test_the_library_refuses_a_godot_shader_named_as_its_include_in_its_own_words(tmp_path):
    """The editor's File > Export goes through ``shader_files``: the same refusal, naming the file, not a flag;
    a name of the user's own (``fog.godot``) is written."""
    from fogcore import io
    from fogcore.errors import UsageError
    from fogcore.export.shader_cli import shader_files

    design = io.load(ROOT / "scenes" / "fig10-bridge-wind.json")
    with pytest.raises(UsageError, match=r"^'.*fog\.gdshaderinc': that is the name of the include written beside"):
        shader_files("godot", design, tmp_path / "fog.gdshaderinc", "test")
    for name in ("fog.gdshader", "fog.godot"):
        assert set(shader_files("godot", design, tmp_path / name, "test")) == {
            tmp_path / name, tmp_path / "fog.gdshaderinc"}
