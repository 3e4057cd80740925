"""trajex.load and trajex.Take: the take's structure, positions equal to `trajex positions`, and
arrays that view trajex's buffers without copying."""

import json
import subprocess

import numpy as np
import pytest

import trajex
from helpers import assert_positions_match_csv

CMU_METRES_PER_UNIT = 0.0254 / 0.45  # ASF ":units length 0.45": inches × 0.45


def amc(data, name):
    return data / "asf-amc" / name[:2] / f"{name}.amc"


def test_structure_matches_trajex_info(data, cli):
    path = amc(data, "86_01")
    take = trajex.load(path)
    info = json.loads(cli.run("info", path, "--json").stdout)
    assert take.joint_names == info["joint_names"]
    assert take.frame_count == info["frames"] == 4579
    assert take.joint_count == len(take.joint_names) == 31
    assert take.fps == info["fps"] == 120
    assert take.frame_time == pytest.approx(1 / 120, rel=1e-15)
    assert take.format == "asf/amc"
    assert take.file == str(path)
    assert take.skeleton_file == str(path.parent / "86.asf")
    # A flat skeleton in depth-first order: one root, every parent before its child.
    assert take.parents[0] == -1
    assert all(0 <= p < j for j, p in enumerate(take.parents) if j > 0)
    assert take.unit_known
    assert take.metres_per_unit == pytest.approx(CMU_METRES_PER_UNIT, rel=1e-15)


def test_skeleton_and_fps_options(data):
    path = amc(data, "02_05")
    take = trajex.load(path, skeleton=path.parent / "02.asf", fps=60)
    assert take.fps == 60
    assert take.skeleton_file == str(path.parent / "02.asf")


# The BVH files state no unit: metres are guessed, and said so (test_units_guessed_warns_...).
@pytest.mark.filterwarnings("ignore:the file does not state its length unit")
@pytest.mark.parametrize("relative", [
    "asf-amc/02/02_05.amc",
    "bvh/cmu-cgspeed/131_03.bvh",
    "bvh/bandai-namco/dataset-1_punch_normal_001.bvh",
])
def test_positions_equal_trajex_positions(data, cli, tmp_path, relative):
    path = data / relative
    take = trajex.load(path)
    p = take.positions()
    assert p.shape == (take.frame_count, take.joint_count, 3)
    assert p.dtype == np.float64
    csv = tmp_path / "positions.csv"
    cli.run("positions", path, "-o", csv)
    assert_positions_match_csv(p, take.joint_names, take.frame_time, csv)
    cli.run("positions", path, "--units", "m", "-o", csv)
    metres = take.positions(units="m")
    assert_positions_match_csv(metres, take.joint_names, take.frame_time, csv)
    np.testing.assert_array_equal(metres, p * take.metres_per_unit)


def test_positions_equal_trajex_positions_npy(data, cli, tmp_path):
    """To 1e-12 against the command line's float64 output, where it writes one (`positions -o
    OUT.npy`); the CSV above carries 10 significant digits only."""
    path = amc(data, "86_01")
    npy = tmp_path / "positions.npy"
    done = subprocess.run([cli.program, "positions", path, "-o", npy], capture_output=True,
                          text=True)
    if done.returncode == 2 and "not as .npy" in done.stderr:
        pytest.skip("this trajex writes positions as .csv only")
    assert done.returncode == 0, done.stderr
    take = trajex.load(path)
    np.testing.assert_allclose(np.load(npy), take.positions(), rtol=0, atol=1e-12)


def test_positions_are_a_shared_view_without_copy(data):
    take = trajex.load(amc(data, "02_05"))
    first, second = take.positions(), take.positions()
    # Both view the take's own buffer, which the arrays keep alive.
    assert first.base is take and second.base is take
    assert not first.flags.owndata and not first.flags.writeable
    assert np.shares_memory(first, second)
    assert first.__array_interface__["data"][0] == second.__array_interface__["data"][0]
    frames = take.frame_count
    # trajex's joint-major layout: each joint's x, y and z over the take are contiguous.
    assert first.strides == (8, 24 * frames, 8 * frames)
    assert first[:, 3, :].flags.f_contiguous
    with pytest.raises(ValueError):
        first[0, 0, 0] = 1.0
    # In metres: a new array (the scaled values are stored nowhere else).
    metres = take.positions(units="m")
    assert metres.flags.owndata and not np.shares_memory(metres, first)
    # The view outlives the name it came from.
    del take
    assert first.base.frame_count == frames
    assert np.isfinite(first).all()


def test_channels_are_the_bvh_values_without_copy(data):
    path = data / "bvh/cmu-cgspeed/131_03.bvh"
    take = trajex.load(path)
    channels = take.channels()
    assert channels.base is take and not channels.flags.owndata
    assert channels.flags.c_contiguous
    assert channels.shape == (take.frame_count, len(take.channel_names))
    assert take.channel_names[:4] == ["Hips.Xposition", "Hips.Yposition", "Hips.Zposition",
                                      "Hips.Zrotation"]
    # The first motion line of the file, read here on its own.
    lines = path.read_text().splitlines()
    first = lines[next(i for i, l in enumerate(lines) if l.startswith("Frame Time")) + 1]
    np.testing.assert_array_equal(channels[0], [float(v) for v in first.split()])


def test_units_guessed_warns_in_metres(project_data):
    take = trajex.load(project_data / "demo/walk.bvh")
    if take.unit_known:
        pytest.skip("the bundled walk states its unit")
    with pytest.warns(UserWarning, match="does not state its length unit"):
        take.positions(units="m")


def test_names_that_are_not_utf8_load(test_data):
    take = trajex.load(test_data / "hostile/bvh_non_utf8_name.bvh")
    assert any("\ufffd" in name for name in take.joint_names)


def test_save_writes_the_take_as_bvh(data, tmp_path):
    take = trajex.load(amc(data, "02_05"))
    out = tmp_path / "02_05.bvh"
    take.save(out)
    again = trajex.load(out)
    assert again.joint_names == take.joint_names
    np.testing.assert_allclose(again.positions(), take.positions(), rtol=0, atol=1e-9)
    # Never over the file a take was read from.
    with pytest.raises(trajex.Error, match="refusing to overwrite an input") as refused:
        again.save(out)
    assert refused.value.file == "path"
    with pytest.raises(trajex.Error, match=r"\.bvh") as refused:
        take.save(tmp_path / "02_05.csv")
    assert refused.value.file == "path"


def test_save_writes_what_trajex_convert_writes(data, cli, tmp_path):
    path = amc(data, "02_05")
    take = trajex.load(path)
    ours, theirs = tmp_path / "module", tmp_path / "cli"
    ours.mkdir()
    theirs.mkdir()
    # The same file names: glTF names the figure and its animation after the file's stem.
    for name in ("02_05.bvh", "02_05.glb", "02_05.gltf"):
        take.save(ours / name)
        cli.run("convert", path, "-o", theirs / name)
        assert (ours / name).read_bytes() == (theirs / name).read_bytes(), name
    assert (ours / "02_05.glb").read_bytes()[:4] == b"glTF"
