"""Comparisons the module's tests share."""

import csv
import json
import math
from pathlib import Path

import numpy as np


def read_positions_csv(path):
    """A `trajex positions` CSV as (frames, joint names, rows of text x, y, z per frame)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["frame", "time", "joint", "x", "y", "z"]
    return rows[1:]


def csv_text(value):
    """A number as trajex's CSV writers print it: 10 significant digits, -0 as 0."""
    if value == 0:
        value = 0.0
    return "%.10g" % value


def assert_positions_match_csv(positions, joint_names, frame_time, path, first_frame=0):
    """Every x, y, z of `positions` (frames × joints × 3) prints as the CSV's text does.

    The CSV holds 10 significant digits, so printing each value the way trajex prints it and
    comparing the text is the tightest check the file allows: any difference is a different
    value, not rounding."""
    rows = read_positions_csv(path)
    frames, joints, _ = positions.shape
    assert len(rows) == frames * joints
    for i, row in enumerate(rows):
        f, j = divmod(i, joints)
        assert int(row[0]) == first_frame + f
        assert row[1] == csv_text((first_frame + f) * frame_time)
        assert row[2] == joint_names[j]
        p = positions[f, j]
        assert row[3:] == [csv_text(p[0]), csv_text(p[1]), csv_text(p[2])], (
            f"frame {f}, joint {joint_names[j]}: {row[3:]} in the CSV, {list(p)} here")


def cli_report(path):
    """A report the command line wrote, without what it says of the files it wrote beside it
    (the module writes none): the output's unit and, for a scene, each character's file."""
    report = json.loads(Path(path).read_text())
    report.pop("output", None)
    if "scene" in report:
        report.pop("units", None)
        report.pop("length_units", None)
        for character in report["characters"]:
            for key in ("bvh", "gltf", "output"):
                character.pop(key, None)
    return report


def assert_same_report(ours, theirs, path="report", rel=0.0):
    """Two reports (dicts from JSON) equal key for key; numbers equal to `rel`."""
    if isinstance(theirs, dict):
        assert isinstance(ours, dict), path
        assert sorted(ours) == sorted(theirs), f"{path}: keys {sorted(ours)} != {sorted(theirs)}"
        for key in theirs:
            assert_same_report(ours[key], theirs[key], f"{path}/{key}", rel)
    elif isinstance(theirs, list):
        assert isinstance(ours, list) and len(ours) == len(theirs), path
        for i, (a, b) in enumerate(zip(ours, theirs)):
            assert_same_report(a, b, f"{path}/{i}", rel)
    elif isinstance(theirs, float) and not isinstance(ours, bool):
        assert isinstance(ours, (int, float)), path
        assert math.isclose(ours, theirs, rel_tol=rel, abs_tol=0.0) or ours == theirs, (
            f"{path}: {ours} != {theirs}")
    else:
        assert ours == theirs and type(ours) is type(theirs), f"{path}: {ours!r} != {theirs!r}"
