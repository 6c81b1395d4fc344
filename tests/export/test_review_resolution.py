"""What ``--resolution N``'s help says is what it bakes: N cells along the box's longest side, the others in
proportion but never under 4 (``resolution_along_longest``'s floor, which the README gives and the help left
out): over a 200 x 1 x 200 slab, 128 is 128 x 4 x 128, not the 128 x 1 x 128 that "in proportion" reads as."""
from __future__ import annotations

import json

import numpy as np

from fogcore.cli import main

PUFF = {"format": "fogdesign", "version": 1, "terms": [{"type": "gaussian", "weight": 0.4, "center": [0, 0.5, 0],
                                                        "sigma": 20.0}]}


def test_the_help_names_the_floor_of_4_that_a_thin_box_gets(tmp_path, capsys):
    design, out = tmp_path / "puff.json", tmp_path / "bake"
    design.write_text(json.dumps(PUFF))
    assert main(["export", "volume", str(design), "--out", str(out), "--bounds", "-100,0,-100,100,1,100",
                 "--resolution", "128", "--format", "npy"]) == 0
    assert np.load(out / "density.npy").shape == (128, 4, 128)                      # [z, y, x]
    capsys.readouterr()
    for command in ("volume", "mitsuba", "blender"):
        try:
            main(["export", command, "--help"])
        except SystemExit:
            pass
        text = " ".join(capsys.readouterr().out.split())
        assert "count them) but at least 4, or N if N is under 4; or NX,NY,NZ" in text, (command, text)
