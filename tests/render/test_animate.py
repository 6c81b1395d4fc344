"""``fogdesign animate``: frames are ``render --time`` images, pieces concatenate, files read back by ffprobe."""
from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fogcore.cli import main
from fogcore.render.recording import GifWriter, Mp4Writer, frame_time, gif_delay, record

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
FIG10 = str(SCENES / "fig10-bridge-wind.json")
BRIDGE = str(SCENES / "bridge.json")
VIEW = ["--scene", BRIDGE, "--camera", "wind", "--size", "96x72", "--fog-size", "48x36"]


def animate(capsys, *argv):
    code = main(["animate", FIG10, *VIEW, *argv])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    return captured.out


def probe(path) -> dict:
    """Debian's ffprobe, an encoder-independent reader: frames counted by decoding."""
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                          "stream=codec_name,pix_fmt,width,height,nb_read_frames,duration", "-of", "json",
                          str(path)], capture_output=True, text=True, check=True).stdout
    return json.loads(out)["streams"][0]


def decode(path, size) -> np.ndarray:
    """Every frame as (n, h, w, 3) uint8, decoded by Debian's ffmpeg."""
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", str(path), "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                         capture_output=True, check=True).stdout
    w, h = size
    return np.frombuffer(raw, dtype=np.uint8).reshape(-1, h, w, 3)


def png(path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))


def test_frame_k_is_render_at_start_plus_k_over_fps(tmp_path, capsys):
    folder = tmp_path / "frames"
    text = animate(capsys, "--start", "1.5", "--duration", "1.5", "--fps", "4", "--out", str(folder))
    assert "6 frames 96x72" in text
    names = sorted(p.name for p in folder.iterdir())
    assert names == [f"frame_{k:05d}.png" for k in range(6)]
    for k in (0, 3, 5):
        t = 1.5 + k / 4
        assert frame_time(1.5, 4, k) == t
        still = tmp_path / f"still{k}.png"
        assert main(["render", FIG10, *VIEW, "--time", repr(t), "--out", str(still)]) == 0
        np.testing.assert_array_equal(png(folder / f"frame_{k:05d}.png"), png(still))
    frames = [png(folder / n) for n in names]
    for a, b in zip(frames, frames[1:]):     # the wind moves the fog between frames
        assert np.abs(a.astype(int) - b.astype(int)).mean() > 0.05


def test_frame_pieces_concatenate_into_the_whole(tmp_path, capsys):
    whole, pieces = tmp_path / "whole", tmp_path / "pieces"
    animate(capsys, "--duration", "1", "--fps", "5", "--out", str(whole))
    for piece in ("0:2", "2:4", "4:"):
        animate(capsys, "--duration", "1", "--fps", "5", "--frames", piece, "--out", str(pieces))
    names = sorted(p.name for p in whole.iterdir())
    assert names == sorted(p.name for p in pieces.iterdir()) and len(names) == 5
    for name in names:
        assert (whole / name).read_bytes() == (pieces / name).read_bytes()
    # video pieces hold their frames: 2 + 3 of the 5
    for piece, n in (("0:2", 2), ("2:5", 3)):
        out = tmp_path / f"piece{n}.mp4"
        animate(capsys, "--duration", "1", "--fps", "5", "--frames", piece, "--out", str(out))
        assert int(probe(out)["nb_read_frames"]) == n


def test_mp4_reads_back_with_its_frames_size_and_duration(tmp_path, capsys):
    out, folder = tmp_path / "wind.mp4", tmp_path / "png"
    animate(capsys, "--duration", "2", "--fps", "6", "--out", str(out))
    animate(capsys, "--duration", "2", "--fps", "6", "--out", str(folder))
    info = probe(out)
    assert (info["codec_name"], info["pix_fmt"], info["width"], info["height"]) == ("h264", "yuv420p", 96, 72)
    assert int(info["nb_read_frames"]) == 12
    assert float(info["duration"]) == pytest.approx(2.0, abs=1e-3)
    video = decode(out, (96, 72)).astype(int)
    assert len(video) == 12
    steps = np.abs(np.diff(video, axis=0)).mean(axis=(1, 2, 3))
    assert np.all(steps > 0.05), steps                    # consecutive frames differ: the fog moves
    for k in (0, 7, 11):                                   # lossy, but the frames are those of the PNGs
        assert np.abs(video[k] - png(folder / f"frame_{k:05d}.png")).mean() < 3.0
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]     # no temporary file left
    mask = os.umask(0)
    os.umask(mask)
    for made in (out, folder / "frame_00000.png"):   # as readable as any file the user writes
        assert made.stat().st_mode & 0o777 == 0o666 & ~mask


def test_gif_reads_back(tmp_path, capsys):
    out = tmp_path / "wind.gif"
    animate(capsys, "--duration", "1", "--fps", "5", "--out", str(out))
    info = probe(out)
    assert (info["width"], info["height"], int(info["nb_read_frames"])) == (96, 72, 5)
    assert float(info["duration"]) == pytest.approx(1.0, abs=0.011)
    with Image.open(out) as gif:
        assert gif.n_frames == 5 and gif.info["loop"] == 0 and gif.info["duration"] == 200


@pytest.mark.parametrize("argv, needle", [
    (["--fps", "0", "--duration", "1", "--out", "{tmp}/a.mp4"], "--fps '0'"),
    (["--fps", "5", "--duration", "1", "--frames", "4:2", "--out", "{tmp}/a"], "--frames '4:2'"),
    (["--fps", "5", "--duration", "1", "--frames", "0:9", "--out", "{tmp}/a"], "frames 0 to 4"),
    (["--fps", "5", "--duration", "1", "--frames", "x", "--out", "{tmp}/a"], "--frames 'x'"),
    (["--fps", "5", "--duration", "-1", "--out", "{tmp}/a"], "--duration '-1'"),
    (["--fps", "5", "--duration", "1", "--start", "nan", "--out", "{tmp}/a"], "--start 'nan'"),
    (["--fps", "5", "--duration", "1", "--size", "95x72", "--out", "{tmp}/a.mp4"], "even width and height"),
    (["--fps", "5", "--duration", "1", "--out", "{tmp}/missing/a.gif"], "does not exist"),
    (["--fps", "5", "--duration", "1", "--method", "magic", "--out", "{tmp}/a"], "--method"),
    (["--fps", "5", "--duration", "1", "--start", "99999.5", "--out", "{tmp}/a"],
     "--duration from --start 99999.5 at --fps 5: the last frame is at 100000.3 s, past the format's"),
    (["--fps", "5", "--duration", "1", "--start=-100000.5", "--out", "{tmp}/a"], "--start '-100000.5'"),
])
def test_bad_flags_exit_2_with_one_line(tmp_path, capsys, argv, needle):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    code = main(["animate", FIG10, *VIEW, *argv])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and needle in err, err
    assert list(tmp_path.iterdir()) == []


def test_missing_duration_without_animation_and_argparse_errors_exit_2(tmp_path, capsys):
    fig6 = str(SCENES / "fig6-cosine-layers.json")
    assert main(["animate", fig6, *VIEW, "--fps", "5", "--out", str(tmp_path / "a")]) == 2
    assert "--duration" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        main(["animate", FIG10, *VIEW, "--duration", "1", "--out", str(tmp_path / "a")])   # no --fps
    assert stop.value.code == 2


def test_a_design_too_short_for_one_frame_is_named_not_a_flag_never_given(tmp_path, capsys):
    """A design whose animation lasts 0.01 s at 5 fps was refused as '--duration 0.01 at --fps 5 makes no
    frame', naming a flag the command did not have; the line names the design's duration now."""
    short = json.loads(Path(FIG10).read_text())
    short["animation"]["duration"] = 0.01
    design = tmp_path / "short.json"
    design.write_text(json.dumps(short))
    assert main(["animate", str(design), *VIEW, "--fps", "5", "--out", str(tmp_path / "a")]) == 2
    err = capsys.readouterr().err.strip()
    assert "--duration 0.01" not in err and len(err.splitlines()) == 1, err
    assert "short.json: its animation's duration at --fps 5: 0.01 s at 5 frames per second makes no frame" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["short.json"]


def test_the_last_frame_at_the_formats_bound_is_recorded(tmp_path, capsys):
    """A recording's last frame may be at 1e5 s, a time ``render --time`` takes (frame k is that image),
    though start + duration (the time after it) is past it."""
    out = animate(capsys, "--fps", "2", "--start", "99999.5", "--duration", "1", "--out", str(tmp_path / "f"))
    assert "t 99999.5 to 100000 s" in out
    assert sorted(p.name for p in (tmp_path / "f").iterdir()) == ["frame_00000.png", "frame_00001.png"]


def test_bad_files_exit_1_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "fogdesign", "version": 1, "terms": [{"type": "cosine", "weight": 1}]}')
    for design, scene, needle in ((str(bad), BRIDGE, "bad.json"), (str(tmp_path / "none.json"), BRIDGE, "none.json"),
                                  (FIG10, str(tmp_path / "scene.json"), "scene.json")):
        code = main(["animate", design, "--scene", scene, "--fps", "5", "--duration", "1",
                     "--out", str(tmp_path / "a.mp4")])
        err = capsys.readouterr().err
        assert code == 1 and len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.json"]


def test_ctrl_c_keeps_a_playable_video(tmp_path):
    """SIGINT in the middle: exit 130, the frames so far in a complete MP4, no temporary file."""
    out = tmp_path / "long.mp4"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", "fogcore.cli", "animate", FIG10, *VIEW, "--duration", "600",
                             "--fps", "10", "--out", str(out)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not any(p.name.startswith(".long-") for p in tmp_path.iterdir()):
        time.sleep(0.1)                       # the encoder has started
    time.sleep(3.0)                           # and has been sent some frames
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "stopped after" in stderr and "Traceback" not in stderr
    n = int(probe(out)["nb_read_frames"])
    assert 1 <= n < 6000 and f"frames 0 to {n - 1}" in stderr
    assert [p.name for p in tmp_path.iterdir()] == ["long.mp4"]


@pytest.mark.parametrize("name", ["clip.gif", "frames"])
def test_sigterm_stops_as_ctrl_c_does(tmp_path, name):
    """``timeout 60 fogdesign animate ... --out clip.gif`` left its hidden ``.clip-*.gif`` when the SIGTERM
    came; now SIGTERM stops after the frame in hand as Ctrl+C does: exit 143, the frames so far kept (the GIF
    closed and playable), no temporary file. The signal is sent once the second frame is written."""
    out = tmp_path / name
    code = ("import os, signal, sys\n"
            "import fogcore.render.animate_cli as cli\n"
            "record = cli.record\n"
            "def rec(*args, progress, **kwargs):\n"
            "    def step(done):\n"
            "        progress(done)\n"
            "        if done == 2:\n"
            "            os.kill(os.getpid(), signal.SIGTERM)\n"
            "    return record(*args, progress=step, **kwargs)\n"
            "cli.record = rec\n"
            "from fogcore.cli import main\n"
            "sys.exit(main(sys.argv[1:]))\n")
    result = subprocess.run([sys.executable, "-c", code, "animate", FIG10, *VIEW, "--fps", "5", "--duration", "2",
                             "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 143, (result.returncode, result.stderr)
    assert result.stderr.endswith(f"fogdesign: stopped after 2 of 10 frames; {out} holds frames 0 to 1\n"), \
        result.stderr
    assert [p.name for p in tmp_path.iterdir()] == [name]
    if out.suffix == ".gif":
        assert Image.open(out).n_frames == 2
    else:
        assert sorted(p.name for p in out.iterdir()) == ["frame_00000.png", "frame_00001.png"]


def test_a_frame_that_cannot_be_written_names_the_flag_not_a_temporary(tmp_path, capsys, monkeypatch):
    """``--out FOLDER`` on a read-only file system said ``fogdesign: [Errno 30] Read-only file system:
    '.../.frame_00000-xru6llig.png'``: the hidden temporary, no flag, no fix (a PNG folder is first written to
    with frame 0; a full disk under a GIF or MP4 fails there too). Now: the line an --out that cannot be
    opened gives, exit 1."""
    import errno

    from fogcore.render import recording

    def read_only(target, image):
        raise OSError(errno.EROFS, "Read-only file system", str(target.parent / ".frame_00000-xxxx.png"))

    monkeypatch.setattr(recording, "write_png", read_only)
    out = tmp_path / "frames"
    code = main(["animate", FIG10, *VIEW, "--fps", "2", "--duration", "1", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and err == (f"fogdesign: --out {str(out)!r}: cannot write there (Read-only file system); "
                                 "give a path in a folder you can write to\n"), err


class FakeRenderer:
    """Frames of a moving gradient, and an error at ``fail_at`` (no GL: tests the recording loop)."""

    def __init__(self, size, fail_at=None):
        self.w, self.h = size
        self.fail_at = fail_at
        self.t = 0.0

    def render(self, camera, size, settings, t=0.0):
        if self.fail_at is not None and t >= self.fail_at:
            raise OSError("disk full")
        self.t = t

    def read_image(self):
        x = np.arange(self.w)[None, :, None] + 40 * self.t
        return np.broadcast_to((x % 256).astype(np.uint8), (self.h, self.w, 3)).copy()


@pytest.mark.parametrize("writer", [Mp4Writer, GifWriter])
def test_a_failed_recording_leaves_nothing_and_a_stopped_one_keeps_its_frames(tmp_path, writer):
    out = tmp_path / f"x{'.mp4' if writer is Mp4Writer else '.gif'}"
    times = [(k, k / 10) for k in range(10)]
    with pytest.raises(OSError):
        record(FakeRenderer((64, 48), fail_at=0.5), None, (64, 48), None, times, writer(out, (64, 48), 10))
    assert list(tmp_path.iterdir()) == []
    asked = []
    stats = record(FakeRenderer((64, 48)), None, (64, 48), None, times, writer(out, (64, 48), 10),
                   should_stop=lambda: asked.append(1) or len(asked) > 4)
    assert stats.stopped and stats.frames == 4
    assert int(probe(out)["nb_read_frames"]) == 4 and [p.name for p in tmp_path.iterdir()] == [out.name]


@pytest.mark.parametrize("fps, shown_fps", [(24, 24), (30, 30), (15, 15), (7, 7), (60, 50), (240, 50)])
def test_a_gif_plays_at_its_frame_rate(tmp_path, fps, shown_fps):
    """Every GIF frame lasted round(100 / fps) hundredths: 24 fps played at 25, 30 at 33.3, 15 at 14.3 (a
    20 s loop lasted 19.2, 18 or 21 s), and from 67 fps on the frames of 1 hundredth played at 10 fps in
    browsers (they show 0 or 1 hundredth as 10). The delays keep to the frames' times: the GIF plays at
    its rate (at most 50 fps, 2 hundredths a frame), pieces add up to the whole, identical frames merge."""
    frames = 2 * fps
    out = tmp_path / "clip.gif"
    record(FakeRenderer((16, 8)), None, (16, 8), None, [(k, float(k)) for k in range(frames)],   # (all distinct)
           GifWriter(out, (16, 8), fps))
    with Image.open(out) as gif:
        delays = []
        for k in range(gif.n_frames):
            gif.seek(k)
            delays.append(gif.info["duration"])
    assert gif.n_frames == frames and sum(delays) == pytest.approx(1000.0 * frames / shown_fps, abs=10)
    assert min(delays) >= 20 and all(d % 10 == 0 for d in delays)
    assert sum(gif_delay(k, fps) for k in range(7)) + sum(gif_delay(k, fps) for k in range(7, frames)) == sum(delays)
    still = tmp_path / "still.gif"
    record(FakeRenderer((16, 8)), None, (16, 8), None, [(k, 0.0) for k in range(frames)], GifWriter(still, (16, 8), fps))
    with Image.open(still) as gif:
        assert gif.n_frames == 1 and gif.info["duration"] == sum(delays)


def test_a_gif_is_written_frame_by_frame_with_each_frame_its_own_colours(tmp_path):
    """The GIF writer kept every frame in memory until it closed (about 1 GB for a 20 s recording at
    1920x1080): now a frame is on disk once the next one differs, and the frames read back are the
    recorded ones, each quantized to 256 colours of its own."""
    rng = np.random.default_rng(3)
    w, h = 40, 24
    images = [rng.integers(0, 256, (h, w, 3), dtype=np.uint8) for _ in range(3)]
    images[1][:, :, 0] = 255                       # a red frame among two others: its own palette
    out = tmp_path / "clip.gif"
    writer = GifWriter(out, (w, h), 10)
    on_disk = []
    for k, image in enumerate(images + [images[2]]):
        writer.write(k, image)
        partial = writer.temp.read_bytes() + b";"
        on_disk.append(0 if len(partial) == 1 else Image.open(io.BytesIO(partial)).n_frames)
    assert on_disk == [0, 1, 2, 2]                 # the last frame waits: the next may be the same
    writer.close()
    with Image.open(out) as gif:
        frames, delays = [], []
        for k in range(gif.n_frames):
            gif.seek(k)
            frames.append(np.asarray(gif.convert("RGB")))
            delays.append(gif.info["duration"])
    assert delays == [100, 100, 200]               # the repeated last frame: one frame of two delays
    for image, read in zip(images, frames):
        quantized = Image.fromarray(image).quantize(colors=256, method=Image.Quantize.MEDIANCUT)
        assert np.array_equal(read, np.asarray(quantized.convert("RGB")))


def test_a_still_stretch_longer_than_a_gif_frame_can_last_is_split():
    """A GIF frame lasts at most 65535 hundredths (a 16-bit field): 11 min of one still image merged
    into one frame overflowed it (OverflowError). It is split into frames that each fit."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "still.gif"
        record(FakeRenderer((16, 8)), None, (16, 8), None, [(k, 0.0) for k in range(660)], GifWriter(out, (16, 8), 1))
        with Image.open(out) as gif:
            delays = []
            for k in range(gif.n_frames):
                gif.seek(k)
                delays.append(gif.info["duration"])
    assert delays == [655000, 5000]
