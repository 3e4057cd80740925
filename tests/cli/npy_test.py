"""trajex positions -o OUT.npy read by numpy.load: frames x joints x 3 float64 in C order with the
joint names beside it, equal to the CSV path's numbers, byte-compatible with numpy.save."""

import csv
import io
import json
import tempfile
from pathlib import Path

import numpy as np
import pytest

from trajex_cli import PROJECT_DATA, real_data, trajex


@pytest.fixture
def out():
    with tempfile.TemporaryDirectory(prefix="trajex-npy-") as d:
        yield Path(d)


def csv_positions(path, frames, joints):
    """The CSV's x, y, z as a frames x joints x 3 array, and its joint names in order."""
    values = np.empty((frames, joints, 3))
    names = []
    with open(path, newline="") as f:
        rows = csv.reader(f)
        assert next(rows) == ["frame", "time", "joint", "x", "y", "z"]
        for i, row in enumerate(rows):
            frame, joint = int(row[0]), i % joints
            if frame == 0:
                names.append(row[2])
            values[frame, joint] = [float(v) for v in row[3:6]]
    return values, names


@pytest.mark.parametrize("take", ["asf-amc/86/86_01.amc", "bvh/bandai-namco/dataset-1_punch_normal_001.bvh"])
def test_array_is_the_csv_in_full_precision(out, take):
    path = real_data() / take
    info = json.loads(trajex("info", "--json", path))
    trajex("positions", path, "-o", out / "p.npy")
    trajex("positions", path, "-o", out / "p.csv")
    array = np.load(out / "p.npy")
    assert array.dtype == np.dtype("<f8")
    assert array.shape == (info["frames"], info["joints"], 3)
    assert array.flags["C_CONTIGUOUS"]
    names = (out / "p.joints.txt").read_text().splitlines()
    assert names == info["joint_names"]
    expected, csv_names = csv_positions(out / "p.csv", info["frames"], info["joints"])
    assert csv_names == names
    # The CSV holds 10 significant digits: the array, rounded so, is the CSV exactly, and the
    # CSV is the array to within that rounding (half a unit in the 10th digit).
    rounded = np.vectorize(lambda v: float(f"{v:.10g}"))(array)
    np.testing.assert_array_equal(rounded, expected)
    np.testing.assert_allclose(array, expected, rtol=5e-10, atol=1e-12)


def test_units_apply_and_the_header_is_numpys(out):
    path = real_data() / "asf-amc/02/02_01.amc"
    info = json.loads(trajex("info", "--json", path))
    trajex("positions", path, "-o", out / "file.npy")
    trajex("positions", path, "--units", "m", "-o", out / "m.npy")
    trajex("positions", path, "--units", "cm", "-o", out / "cm.npy")
    file_units = np.load(out / "file.npy")
    metres_per_unit = info["units"]["metres_per_unit"]
    np.testing.assert_allclose(np.load(out / "m.npy"), file_units * metres_per_unit, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.load(out / "cm.npy"), file_units * metres_per_unit / 0.01, rtol=1e-12, atol=1e-10)
    # In metres a walking CMU subject's joints span 1.3 to 1.7 m vertically (heels to the base
    # of the head, y up; with the head's end site the rest pose stands 1.54 m, units_npy_test).
    heights = np.ptp(np.load(out / "m.npy")[:, :, 1], axis=1)
    assert 1.3 < np.median(heights) < 1.7
    # The file is what numpy.save writes for the same array, header and data, byte for byte.
    saved = io.BytesIO()
    np.save(saved, file_units)
    assert (out / "file.npy").read_bytes() == saved.getvalue()


def test_bundled_walk_loads_memory_mapped(out):
    walk = PROJECT_DATA / "demo" / "walk.bvh"
    trajex("positions", walk, "-o", out / "walk.npy")
    mapped = np.load(out / "walk.npy", mmap_mode="r")
    header_bytes = (out / "walk.npy").stat().st_size - mapped.nbytes
    assert header_bytes % 64 == 0
    assert mapped.shape[2] == 3
    assert np.isfinite(mapped).all()
