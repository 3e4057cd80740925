"""docs/example.py runs on a real take and writes a real plot."""

import os
import pathlib
import subprocess
import sys

import matplotlib.image
import numpy as np

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "docs/example.py"


def test_example_plots_a_trajectory_before_and_after(data, tmp_path):
    png = tmp_path / "punch.png"
    done = subprocess.run([sys.executable, EXAMPLE, data / "asf-amc/02/02_05.amc", "rwrist", png],
                          capture_output=True, text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    assert f"wrote {png}" in done.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # A 10 × 7 in figure at 100 dpi with three panels of lines: tens of kilobytes, not a blank.
    assert png.stat().st_size > 30_000
    image = matplotlib.image.imread(png)
    assert image.shape[:2] == (700, 1000)
    # Both curves are drawn: the grey of the input and the vermilion of the result.
    rgb = (image[..., :3] * 255).round().astype(int)
    assert (np.abs(rgb - [0xD5, 0x5E, 0x00]).sum(axis=-1) < 30).sum() > 2000
    assert (np.abs(rgb - [115, 115, 115]).sum(axis=-1) < 30).sum() > 500
