"""trajex.Error: what trajex refuses, with the file (or keyword argument) and line, as the
command line reports it on stderr with exit code 2."""

import math

import pytest

import trajex

GOOD_BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Chest
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 10 0
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0
1 90 0 0 0 0 5 0 0
2 90 0 0 0 0 10 0 0
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture
def take(tmp_path):
    return trajex.load(write(tmp_path, "good.bvh", GOOD_BVH))


def test_a_broken_file_names_its_file_and_line(tmp_path, cli):
    path = write(tmp_path, "broken.bvh", GOOD_BVH.replace("OFFSET 0 10 0\n    CHANNELS",
                                                          "OFFSET 0 ten 0\n    CHANNELS"))
    with pytest.raises(trajex.Error) as raised:
        trajex.load(path)
    e = raised.value
    assert isinstance(e, ValueError)
    assert e.file == str(path)
    assert e.line == 8
    assert str(e) == f"{path}:8: {e.message}"
    # The same line the command line prints.
    done = cli.run("info", path, expect=2)
    assert str(e) in done.stderr


def test_a_missing_frame_is_on_its_line(tmp_path):
    path = write(tmp_path, "short.bvh", GOOD_BVH.replace("2 90 0 0 0 0 10 0 0\n", ""))
    with pytest.raises(trajex.Error) as raised:
        trajex.load(path)
    assert raised.value.file == str(path)
    assert raised.value.line is not None and raised.value.line > 0


def test_a_missing_file(tmp_path):
    with pytest.raises(trajex.Error) as raised:
        trajex.load(tmp_path / "nothing.bvh")
    assert raised.value.file == str(tmp_path / "nothing.bvh")
    assert raised.value.line is None


def test_a_malformed_file_of_the_project(test_data):
    broken = sorted((test_data / "malformed").glob("*.bvh"))
    assert broken, "tests/data/malformed has BVH files"
    for path in broken:
        with pytest.raises(trajex.Error) as raised:
            trajex.load(path)
        assert raised.value.file == str(path), path


def test_options_are_named_as_keywords(take, cli, tmp_path):
    with pytest.raises(trajex.Error) as raised:
        trajex.filter(take, mode="seed", sigma="0.1")
    e = raised.value
    assert e.file == "sigma" and e.line is None
    assert str(e) == f"sigma: {e.message}"
    done = cli.run("filter", take.file, "--mode", "seed", "--sigma", "0.1", "-o",
                   tmp_path / "f.csv", expect=2)
    assert f"--sigma: {e.message}" in done.stderr

    with pytest.raises(trajex.Error, match="^sigma_range: ") as raised:
        trajex.stretch(take, stretch=2, sigma_range="0.4f")
    with pytest.raises(trajex.Error, match="^mode: "):
        trajex.filter(take, mode="sharpen", sigma="0.1s")
    with pytest.raises(trajex.Error, match="^extrapolation: expected a number from 0 to 100"):
        trajex.stretch(take, stretch=2, extrapolation=200)
    with pytest.raises(trajex.Error, match="^frames: "):
        trajex.stretch(take, stretch=2, frames="1:9")
    with pytest.raises(trajex.Error, match="unknown joint"):
        trajex.stretch(take, stretch=2, joints=["Neck"])
    with pytest.raises(trajex.Error, match="^fps: "):
        trajex.load(take.file, fps=0)


def test_numbers_the_command_line_would_refuse(take):
    for value in (math.nan, math.inf):
        with pytest.raises(trajex.Error, match="^amount: "):
            trajex.exaggerate(take, amount=value)
        with pytest.raises(trajex.Error, match="^stretch: "):
            trajex.stretch(take, stretch=value)
    with pytest.raises(trajex.Error, match="^age: "):
        trajex.retarget(take, to="child", age=0)
    with pytest.raises(trajex.Error, match="^velocity_ratio: "):
        trajex.retarget(take, to="child", age=6, velocity_ratio=math.nan)


def test_one_exaggeration_at_a_time(take):
    with pytest.raises(trajex.Error, match="^exaggerate: choose one"):
        trajex.exaggerate(take, amount=0.01, stretch=2)
    with pytest.raises(trajex.Error, match="^exaggerate: choose one"):
        trajex.exaggerate(take)
    with pytest.raises(trajex.Error, match="^stretch: "):
        trajex.stretch(take, target={"Chest": (0, 1, 2)}, stretch=2)


def test_wrong_types_and_keywords_are_type_errors(take):
    with pytest.raises(TypeError, match="frames"):
        trajex.stretch(take, stretch=2, frames=1.5)
    with pytest.raises(TypeError, match="joints"):
        trajex.stretch(take, stretch=2, joints=[1, 2])
    with pytest.raises(TypeError):
        trajex.exaggerate(take, amount=0.01, keep_fet=True)
    with pytest.raises(TypeError):
        trajex.filter(take, sigma="0.1s")  # mode is required, as --mode is


def test_scene_and_benchmark_errors_name_their_file(tmp_path, test_data, cli):
    scene = test_data / "hostile/scene_age_overflow.json"
    with pytest.raises(trajex.Error) as raised:
        trajex.compose(scene)
    e = raised.value
    assert e.file == str(scene) and e.line == 1
    assert "/characters/0/retarget/age" in e.message
    assert str(e) in cli.run("compose", scene, "-o", tmp_path / "out", expect=2).stderr
    # A scene whose age is out of range: the JSON field, as the command line names it.
    bad = write(tmp_path, "old.json", '{"characters": [{"name": "a", "file": "%s", "retarget": '
                '{"to": "child", "age": 120}}]}' % (test_data.parent.parent / "data/demo/walk.bvh"))
    with pytest.raises(trajex.Error) as raised:
        trajex.compose(bad)
    assert raised.value.file == str(bad)
    assert str(raised.value) in cli.run("compose", bad, "-o", tmp_path / "out", expect=2).stderr

    with pytest.raises(trajex.Error, match="is not a folder") as raised:
        trajex.segment_eval_benchmark(tmp_path / "no-benchmark")
    assert raised.value.file == str(tmp_path / "no-benchmark")
