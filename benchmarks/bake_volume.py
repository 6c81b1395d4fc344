"""Seconds to bake a design into density.npy / .vol / .vdb, and the peak memory, at 128^3 and 512^3.

    python benchmarks/bake_volume.py [--sizes 128,512] [--formats npy,vol,vdb] [--designs fig7] [--json FILE]

Each case runs in its own process (so its peak resident memory, from
getrusage, is its own) over the bundled scene the design belongs to (figure 10:
the bridge; the others: the countryside), with every core. Prints one line per
case and a table; ``--json`` also writes the records.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenes"
DESIGNS = sorted(SCENES.glob("fig*.json")) + [SCENES / "mix16.json"]


def scene_for(design: Path) -> Path:
    return SCENES / ("bridge.json" if "bridge" in design.name else "countryside.json")


def one(design: Path, n: int, formats: list[str]) -> dict:
    """Bake one case in this process and return its record."""
    sys.path.insert(0, str(ROOT))
    import fogcore
    from fogcore.export.grid import BakeGrid
    from fogcore.export.volume import export_volume
    from fogcore.scene import load_scene

    d = fogcore.load(design)
    bounds = load_scene(scene_for(design)).bounds
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    with tempfile.TemporaryDirectory(prefix="bake-bench-") as out:
        start = time.perf_counter()
        files = export_volume(d, out, BakeGrid(tuple(map(tuple, bounds)), (n, n, n)), [0.0], formats=formats)
        seconds = time.perf_counter() - start
        sizes = {f.suffix[1:]: f.stat().st_size for f in files if f.suffix != ".json"}
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"design": design.name, "resolution": n, "terms": len(d.terms), "seconds": round(seconds, 2),
            "mcells_per_s": round(n ** 3 / seconds / 1e6, 2), "peak_rss_mb": round(peak / 1024, 1),
            "rss_before_mb": round(base / 1024, 1), "file_mb": {k: round(v / 2 ** 20, 1) for k, v in sizes.items()},
            "formats": formats, "cores": os.cpu_count()}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", default="128,512")
    p.add_argument("--formats", default="npy,vol,vdb")
    p.add_argument("--designs", default="", help="only the designs whose file name contains this")
    p.add_argument("--json", metavar="FILE")
    p.add_argument("--one", nargs=2, metavar=("DESIGN", "N"), help=argparse.SUPPRESS)
    args = p.parse_args()
    formats = args.formats.split(",")
    if args.one:
        print(json.dumps(one(Path(args.one[0]), int(args.one[1]), formats)))
        return
    records = []
    for n in (int(s) for s in args.sizes.split(",")):
        for design in (d for d in DESIGNS if args.designs in d.name):
            out = subprocess.run([sys.executable, __file__, "--formats", args.formats, "--one", str(design), str(n)],
                                 capture_output=True, text=True, check=True).stdout
            record = json.loads(out.strip().splitlines()[-1])
            records.append(record)
            print(f"{record['design']:<28} {n:>4}^3  {record['seconds']:>7.2f} s  "
                  f"{record['mcells_per_s']:>6.2f} Mcells/s  peak {record['peak_rss_mb']:>7.1f} MB  "
                  f"files {record['file_mb']}", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(records, indent=2) + "\n")


if __name__ == "__main__":
    main()
