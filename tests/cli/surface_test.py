"""trajex exaggerate --surface read back as a Python user reads it: the NumPy array with
numpy.load, the Point Cache 2 with numpy.fromfile, the OBJ as text; the volumes the report gives
recomputed from those files alone; and every bad request refused with exit code 2, an error
naming the option, and no file written."""

import json
import tempfile
from pathlib import Path

import numpy as np
import pytest

from trajex_cli import PROJECT_DATA, run, trajex

WALK = PROJECT_DATA / "demo" / "walk.bvh"


@pytest.fixture
def out():
    with tempfile.TemporaryDirectory(prefix="trajex-surface-") as d:
        yield Path(d)


def read_pc2(path):
    """(start frame, sampling, frames x vertices x 3) of a Point Cache 2 file."""
    raw = path.read_bytes()
    assert raw[:12] == b"POINTCACHE2\0"
    version, vertices = np.frombuffer(raw, "<i4", 2, 12)
    start, sampling = np.frombuffer(raw, "<f4", 2, 20)
    (frames,) = np.frombuffer(raw, "<i4", 1, 28)
    assert version == 1
    data = np.frombuffer(raw, "<f4", offset=32)
    assert data.size == frames * vertices * 3
    return start, sampling, data.reshape(frames, vertices, 3)


def read_obj(path):
    vertices, faces = [], []
    for line in path.read_text().splitlines():
        if line.startswith("v "):
            vertices.append([float(x) for x in line.split()[1:]])
        elif line.startswith("f "):
            faces.append([int(x) - 1 for x in line.split()[1:]])
    return np.array(vertices), np.array(faces)


def volumes(frames, faces):
    """Enclosed volume of every frame (divergence theorem), in the files' unit cubed."""
    a, b, c = (frames[:, faces[:, k]].astype(np.float64) for k in range(3))
    return np.einsum("fti,fti->f", a, np.cross(b, c)) / 6


def test_the_files_agree_and_hold_the_reported_volumes(out):
    trajex("exaggerate", WALK, "--surface", "--amount", "0.02", "--frames", "100:400",
           "-o", out / "s.npy", "--mesh", out / "s.obj", "--report", out / "r.json")
    trajex("exaggerate", WALK, "--surface", "--amount", "0.02", "--frames", "100:400",
           "-o", out / "s.pc2")
    report = json.loads((out / "r.json").read_text())
    array = np.load(out / "s.npy")
    assert array.dtype == np.float32 and array.shape == (301, report["vertices"], 3)
    start, sampling, cache = read_pc2(out / "s.pc2")
    assert (start, sampling) == (100, 1)
    np.testing.assert_array_equal(cache, array)
    vertices, faces = read_obj(out / "s.obj")
    assert faces.shape == (report["triangles"], 3) and faces.min() == 0
    assert faces.max() == report["vertices"] - 1
    np.testing.assert_allclose(vertices, array[0], atol=2e-6)
    # A person in metres: about 1.7 m tall, some 70 litres.
    assert 1.4 < array[0, :, 1].max() - array[0, :, 1].min() < 2.0
    v = volumes(array, faces)
    np.testing.assert_allclose(v, report["frames"]["volume_m3"], rtol=1e-5)
    assert 0.04 < v[0] < 0.12
    skinned = np.array(report["frames"]["volume_skinned_m3"])
    change = np.abs(v / skinned - 1).max()
    assert change == pytest.approx(report["volume_change_filtered_max_relative"], rel=1e-3)
    assert change > 1e-3, "the exaggeration changes the volume"
    assert report["flipped_triangle_frames"] == sum(report["frames"]["flipped_triangles"])


def test_keep_volume_holds_every_frame_to_the_skinned_volume(out):
    trajex("exaggerate", WALK, "--surface", "--keep-volume", "--amount", "0.02",
           "-o", out / "s.npy", "--mesh", out / "s.obj", "--report", out / "r.json")
    report = json.loads((out / "r.json").read_text())
    _, faces = read_obj(out / "s.obj")
    v = volumes(np.load(out / "s.npy"), faces)
    np.testing.assert_allclose(v, report["frames"]["volume_skinned_m3"], rtol=3e-5)
    assert report["volume_change_filtered_max_relative"] > 1e-3
    assert 0 < report["offset_max_m"] < 0.01


@pytest.mark.parametrize("args, option", [
    (["--stretch", "2"], "--surface"),
    ([], "--surface"),
    (["--amount", "0.01", "--keep-feet"], "--keep-feet"),
    (["--amount", "0.01", "--sigma", "100s"], "--sigma"),
    (["--amount", "0.01", "--frames", "0:99999"], "--frames"),
    (["--mode", "seed", "--amount", "0.01"], "--amount"),
])
def test_a_bad_request_is_refused_before_anything_is_written(out, args, option):
    done = run("exaggerate", WALK, "--surface", *args, "-o", out / "s.pc2")
    assert done.returncode == 2, done.stderr
    assert option in done.stderr
    assert list(out.iterdir()) == []


def test_outputs_of_the_wrong_kind_and_options_without_surface_are_refused(out):
    done = run("exaggerate", WALK, "--surface", "--amount", "0.01", "-o", out / "s.bvh")
    assert done.returncode == 2 and "--output" in done.stderr
    done = run("exaggerate", WALK, "--surface", "--amount", "0.01", "-o", out / "s.pc2",
               "--mesh", out / "m.npy")
    assert done.returncode == 2 and "--mesh" in done.stderr
    done = run("exaggerate", WALK, "--amount", "0.01", "--keep-volume", "-o", out / "s.bvh")
    assert done.returncode == 2 and "--keep-volume" in done.stderr
    done = run("render", WALK, "--surface", "--mode", "cartoon", "--frame", "3",
               "-o", out / "x.png")
    assert done.returncode == 2 and "--show body" in done.stderr
    assert list(out.iterdir()) == []


def test_a_surface_beyond_the_memory_budget_is_refused(out):
    done = run("exaggerate", WALK, "--surface", "--amount", "0.01", "-o", out / "s.pc2",
               env={"TRAJEX_MEMORY_BUDGET": "20M"})
    assert done.returncode == 2 and "surface" in done.stderr, done.stderr
    assert list(out.iterdir()) == []


def test_an_input_is_never_overwritten(out):
    take = out / "walk.bvh"
    take.write_bytes(WALK.read_bytes())
    done = run("exaggerate", take, "--surface", "--amount", "0.01", "-o", out / "s.pc2",
               "--mesh", out / "s.obj", "--report", take)
    assert done.returncode == 2
    assert take.read_bytes() == WALK.read_bytes()
