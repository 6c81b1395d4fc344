"""Run exported fog functions inside real compilers and runtimes, on N segments, and read f back.

* :func:`glslang` compiles text with Debian's ``glslangValidator`` (GLSL, or HLSL with ``-D``);
* :func:`run_wgsl` / :func:`run_spirv` run a compute shader on wgpu (wgpu-py) over Mesa's
  Vulkan CPU driver (lavapipe), the WGSL export or the SPIR-V glslang made of the HLSL export;
* :func:`run_glsl` runs a GLSL 4.30 compute shader on the OpenGL driver (Mesa llvmpipe via EGL).

Every runner returns an (N, 4) float32 array per segment (eye, p, t):
(fog_optical_depth, fog_transmittance, fog_density at p, 0).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

WORKGROUP = 64


def tool(name: str) -> str:
    path = shutil.which(name)
    assert path, f"{name} is missing: `make test` installs it (scripts/system-deps.sh test)"
    return path


def glslang(text: str, suffix: str, *flags: str) -> tuple[int, str, bytes | None]:
    """(exit status, messages, SPIR-V bytes when -V was given) of glslangValidator on ``text``."""
    with tempfile.TemporaryDirectory() as folder:
        src = Path(folder) / f"shader{suffix}"
        src.write_text(text)
        spv = Path(folder) / "out.spv"
        extra = ["-o", str(spv)] if "-V" in flags else []
        run = subprocess.run([tool("glslangValidator"), *flags, str(src), *extra], capture_output=True, text=True)
        data = spv.read_bytes() if spv.exists() and run.returncode == 0 else None
        return run.returncode, run.stdout + run.stderr, data


def pack_segments(eyes, ends, times) -> np.ndarray:
    data = np.zeros((len(eyes), 8), dtype=np.float32)
    data[:, 0:3] = eyes
    data[:, 3] = times
    data[:, 4:7] = ends
    return data


WGSL_MAIN = """
struct FogTestSegment { eye: vec4<f32>, p: vec4<f32>, };
@group(0) @binding(0) var<storage, read_write> segments: array<FogTestSegment>;
@group(0) @binding(1) var<storage, read_write> results: array<vec4<f32>>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&segments)) { return; }
    let s = segments[i];
    results[i] = vec4<f32>(fog_optical_depth(s.eye.xyz, s.p.xyz, s.eye.w),
                           fog_transmittance(s.eye.xyz, s.p.xyz, s.eye.w), fog_density(s.p.xyz, s.eye.w), 0.0);
}
"""

#: fog_apply on a fixed scene colour and sun (see APPLY_COLOR, APPLY_SUN) instead of tau, f and K
WGSL_APPLY_MAIN = WGSL_MAIN.replace(
    "results[i] = vec4<f32>(fog_optical_depth(s.eye.xyz, s.p.xyz, s.eye.w),\n"
    "                           fog_transmittance(s.eye.xyz, s.p.xyz, s.eye.w), fog_density(s.p.xyz, s.eye.w), 0.0);",
    "results[i] = vec4<f32>(fog_apply(vec3<f32>(0.2, 0.5, 0.8), s.eye.xyz, s.p.xyz, s.eye.w,"
    " vec3<f32>(0.3, 0.8, -0.5)), 0.0);")
APPLY_COLOR = (0.2, 0.5, 0.8)
APPLY_SUN = (0.3, 0.8, -0.5)

HLSL_MAIN = """
struct FogTestSegment { float4 eye; float4 p; };
[[vk::binding(0, 0)]] RWStructuredBuffer<FogTestSegment> segments;
[[vk::binding(1, 0)]] RWStructuredBuffer<float4> results;
[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    uint n, stride;
    segments.GetDimensions(n, stride);
    if (id.x >= n) return;
    FogTestSegment s = segments[id.x];
    results[id.x] = float4(fog_optical_depth(s.eye.xyz, s.p.xyz, s.eye.w),
                           fog_transmittance(s.eye.xyz, s.p.xyz, s.eye.w), fog_density(s.p.xyz, s.eye.w), 0.0);
}
"""

GLSL_MAIN = """
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer FogTestSegments { vec4 segments[]; };
layout(std430, binding = 1) writeonly buffer FogTestResults { vec4 results[]; };
uniform int fog_test_count;
void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= fog_test_count) return;
    vec4 e = segments[2 * i];
    vec4 p = segments[2 * i + 1];
    results[i] = vec4(fog_optical_depth(e.xyz, p.xyz, e.w), fog_transmittance(e.xyz, p.xyz, e.w),
                      fog_density(p.xyz, e.w), 0.0);
}
"""

_device = None


def device():
    """The wgpu device on the Vulkan CPU adapter (llvmpipe), created once."""
    global _device
    if _device is None:
        os.environ.setdefault("XDG_RUNTIME_DIR", tempfile.mkdtemp(prefix="fogtest-xdg-"))
        import wgpu

        adapter = wgpu.gpu.request_adapter_sync(power_preference="low-power")
        assert adapter is not None, "no wgpu adapter: `make test` installs mesa-vulkan-drivers (lavapipe)"
        _device = adapter.request_device_sync()
    return _device


def _run_module(module, data: np.ndarray) -> np.ndarray:
    import wgpu

    dev = device()
    n = len(data)
    usage = wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC
    src = dev.create_buffer_with_data(data=data.tobytes(), usage=usage)
    out = dev.create_buffer(size=16 * n, usage=usage)
    pipeline = dev.create_compute_pipeline(layout="auto", compute={"module": module, "entry_point": "main"})
    group = dev.create_bind_group(layout=pipeline.get_bind_group_layout(0), entries=[
        {"binding": 0, "resource": {"buffer": src, "offset": 0, "size": src.size}},
        {"binding": 1, "resource": {"buffer": out, "offset": 0, "size": out.size}}])
    encoder = dev.create_command_encoder()
    compute = encoder.begin_compute_pass()
    compute.set_pipeline(pipeline)
    compute.set_bind_group(0, group)
    compute.dispatch_workgroups((n + WORKGROUP - 1) // WORKGROUP)
    compute.end()
    dev.queue.submit([encoder.finish()])
    return np.frombuffer(dev.queue.read_buffer(out), dtype=np.float32).reshape(n, 4).copy()


def run_wgsl(functions: str, eyes, ends, times, main: str = WGSL_MAIN) -> np.ndarray:
    module = device().create_shader_module(code=functions + main)
    return _run_module(module, pack_segments(eyes, ends, times))


def run_spirv(spirv: bytes, eyes, ends, times) -> np.ndarray:
    module = device().create_shader_module(code=spirv)
    return _run_module(module, pack_segments(eyes, ends, times))


def hlsl_to_spirv(functions: str) -> bytes:
    status, messages, spirv = glslang(functions + HLSL_MAIN, ".hlsl", "-D", "-e", "main", "-S", "comp", "-V")
    assert status == 0, messages
    return spirv


def run_glsl(ctx, functions: str, eyes, ends, times) -> np.ndarray:
    shader = ctx.compute_shader("#version 430\n" + functions + GLSL_MAIN)
    data = pack_segments(eyes, ends, times)
    n = len(data)
    src = ctx.buffer(data.tobytes())
    out = ctx.buffer(reserve=16 * n)
    src.bind_to_storage_buffer(0)
    out.bind_to_storage_buffer(1)
    shader["fog_test_count"] = n
    shader.run(group_x=(n + WORKGROUP - 1) // WORKGROUP)
    result = np.frombuffer(out.read(), dtype=np.float32).reshape(n, 4).copy()
    for obj in (src, out, shader):
        obj.release()
    return result
