"""The operations through the module agree with the command line on the same options: the
report dicts are the --report files, and the trajectories and takes are the files it writes."""

import csv
import json

import numpy as np
import pytest

import trajex
from helpers import assert_positions_match_csv, assert_same_report, cli_report, csv_text

# BVH files hold the shortest text that reads back to each channel value, so a take written by
# the command line reads back to the same channels; positions computed again from them differ
# from the solver's own by rounding only (file units; CMU heights are about 30 units).
POSITIONS_FROM_BVH = 1e-9


@pytest.fixture(scope="module")
def punch(data):
    return trajex.load(data / "asf-amc/02/02_05.amc")


def assert_take_matches_bvh(take, path):
    written = trajex.load(path)
    assert written.joint_names == take.joint_names
    assert written.parents == take.parents
    assert written.fps == take.fps
    np.testing.assert_array_equal(written.channels(), take.channels())
    np.testing.assert_allclose(written.positions(), take.positions(), rtol=0,
                               atol=POSITIONS_FROM_BVH)


def test_exaggerate_a_stretched_punch(punch, cli, tmp_path):
    options = dict(stretch=3, joints=["rwrist"], frames="300:420")
    out = trajex.exaggerate(punch, **options)
    bvh, report = tmp_path / "punch.bvh", tmp_path / "punch.json"
    cli.run("exaggerate", punch.file, "--stretch", 3, "--joints", "rwrist", "--frames", "300:420",
            "-o", bvh, "--report", report)
    assert_same_report(out.report, cli_report(report))
    assert_take_matches_bvh(out.take, bvh)
    # The report's end point is met by the positions handed back.
    end = out.report["ik"]["target_end_points"][0]
    assert end["joint"] == "rwrist" and end["frame"] == 420 and end["reached"]
    wrist = punch.joint_names.index("rwrist")
    target = np.array(out.report["segments"][0]["joints"][0]["target"])
    assert np.linalg.norm(out.take.positions()[420, wrist] - target) == pytest.approx(
        end["end_point_error_after_ik"], abs=1e-12)
    assert out.targets.shape == punch.positions().shape
    # Tuples, lists and strings are the same options.
    again = trajex.exaggerate(punch, stretch=3, joints="rwrist", frames=(300, 420))
    np.testing.assert_array_equal(again.take.channels(), out.take.channels())


def test_exaggerate_with_a_filter_and_held_feet(data, cli, tmp_path):
    walk = trajex.load(data / "asf-amc/02/02_01.amc")
    out = trajex.exaggerate(walk, amount=0.01, sigma="0.1s", keep_feet=True)
    bvh, report = tmp_path / "walk.bvh", tmp_path / "walk.json"
    cli.run("exaggerate", walk.file, "--amount", 0.01, "--sigma", "0.1s", "--keep-feet", "-o", bvh,
            "--report", report)
    assert_same_report(out.report, cli_report(report))
    assert out.report["ik"]["keep_feet"] is True
    assert_take_matches_bvh(out.take, bvh)


def test_stretch(punch, cli, tmp_path):
    target = {"rwrist": (1.3178, 23.8183, 2.1640)}
    out = trajex.stretch(punch, target=target, frames="300:420")
    positions, report = tmp_path / "stretch.csv", tmp_path / "stretch.json"
    cli.run("stretch", punch.file, "--target", "rwrist=1.3178,23.8183,2.1640", "--frames",
            "300:420", "-o", positions, "--report", report)
    assert_same_report(out.report, cli_report(report))
    assert_positions_match_csv(out.positions, punch.joint_names, punch.frame_time, positions)
    assert out.positions.base is not None and not out.positions.flags.owndata


def test_filter(punch, cli, tmp_path):
    out = trajex.filter(punch, mode="seed", sigma="0.7f", frames="300:420", response=True,
                        bone_lengths=True)
    files = {k: tmp_path / f"{k}.csv" for k in ("filtered", "response", "bones")}
    cli.run("filter", punch.file, "--mode", "seed", "--sigma", "0.7f", "--frames", "300:420",
            "-o", files["filtered"], "--response", files["response"], "--bone-lengths",
            files["bones"])
    assert out.first_frame == 300
    assert out.positions.shape == (121, punch.joint_count, 3)
    assert_positions_match_csv(out.positions, punch.joint_names, punch.frame_time,
                               files["filtered"], first_frame=300)
    with open(files["response"], newline="") as f:
        rows = list(csv.reader(f))[1:]
    for i, row in enumerate(rows):
        frame, joint = divmod(i, punch.joint_count)
        r = out.response[frame, joint]
        assert row[3:] == [csv_text(v) for v in (*r, np.linalg.norm(r))]
    with open(files["bones"], newline="") as f:
        rows = list(csv.reader(f))[1:]
    bones = len(out.bones)
    assert out.bone_lengths.shape == out.bone_change.shape == (121, bones)
    for i, row in enumerate(rows):
        frame, bone = divmod(i, bones)
        assert row[2] == out.bones[bone]
        assert row[3:] == [csv_text(out.bone_lengths[frame, bone]),
                           csv_text(out.bone_change[frame, bone])]
    assert out.report["mode"] == "seed" and out.report["sigma"] == "0.7f"


def test_retarget_to_a_child(data, cli, tmp_path):
    walk = trajex.load(data / "asf-amc/02/02_01.amc")
    out = trajex.retarget(walk, to="child", age=6, method="sync")
    bvh, report = tmp_path / "child.bvh", tmp_path / "child.json"
    cli.run("retarget", walk.file, "--to", "child", "--age", 6, "--method", "sync", "-o", bvh,
            "--report", report)
    assert_same_report(out.report, cli_report(report))
    assert_take_matches_bvh(out.take, bvh)


def test_compose_a_scene(project_data, cli, tmp_path):
    scene_file = project_data / "scenes/hand_in_hand.json"
    scene = trajex.compose(scene_file)
    folder, report = tmp_path / "scene", tmp_path / "scene.json"
    cli.run("compose", scene_file, "-o", folder, "--report", report)
    theirs = cli_report(report)
    assert_same_report(scene.report, theirs)
    assert [c.name for c in scene.characters] == ["adult", "child"]
    assert scene.contacts == scene.report["contacts"] and scene.contacts[0]["held_within_tolerance"]
    for c in scene.characters:
        assert_take_matches_bvh(c.take, folder / f"{c.name}.bvh")
        assert c.source.frame_count > 0


def test_segment_and_score_against_labels(data, cli, tmp_path):
    take = trajex.load(data / "asf-amc/86/86_01.amc")
    seg = trajex.segment(take)
    segments, js, cue = tmp_path / "s.csv", tmp_path / "s.json", tmp_path / "cue.csv"
    cli.run("segment", take.file, "-o", segments, "--json", js, "--cue", cue)
    assert_same_report(seg.report, json.loads(js.read_text()))
    assert seg.segments == seg.report["segments"]
    assert seg.cuts == [s["end_frame"] for s in seg.segments[:-1]]
    assert len(seg.cuts) > 3
    with open(cue, newline="") as f:
        rows = list(csv.reader(f))[1:]
    assert [r[2] for r in rows] == [csv_text(v) for v in seg.cue]
    assert seg.cue.shape == (take.frame_count,)

    labels = data / "segmentation/cmu86_segments.csv"
    scored = trajex.segment_eval(seg, truth=labels, trial="86_01")
    from_file = trajex.segment_eval(segments, truth=labels, trial="86_01", tolerance="1s")
    done = cli.run("segment-eval", "--truth", labels, "--trial", "86_01", "--pred", segments,
                   "--json")
    assert_same_report(scored, json.loads(done.stdout))
    assert_same_report(from_file, scored)
    assert scored["tp"] > 0 and 0 < scored["f1"] <= 1

    # Another method and its options, as `trajex segment --method pca --pca-ksigma 2`.
    pca = trajex.segment(take, method="pca", pca_ksigma=2)
    cli.run("segment", take.file, "--method", "pca", "--pca-ksigma", 2, "-o", segments, "--json",
            js)
    assert_same_report(pca.report, json.loads(js.read_text()))


def test_segment_keeps_transitions_when_asked(data, cli, tmp_path):
    # 86_09 sits down and stands up; by default each transition joins the activity it leads
    # into, as `trajex segment`; keep_transitions=True is `--keep-transitions`.
    take = trajex.load(data / "asf-amc/86/86_09.amc")
    joined = trajex.segment(take)
    kept = trajex.segment(take, keep_transitions=True)
    assert len(kept.cuts) == len(joined.cuts) + 2
    js = tmp_path / "s.json"
    cli.run("segment", take.file, "--keep-transitions", "-o", tmp_path / "s.csv", "--json", js)
    assert_same_report(kept.report, json.loads(js.read_text()))
