#!/usr/bin/env python3
"""Loads a take, exaggerates it and plots one joint's trajectory before and after.

    PYTHONPATH=build/release/python/module python3 docs/example.py TAKE JOINT OUT.png

e.g. ../shared/data/mocap/asf-amc/02/02_05.amc rwrist punch.png (after `cmake --install`, the
module is on Python's path without PYTHONPATH).
"""

import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt

import trajex


def main(take_path, joint, png):
    take = trajex.load(take_path)
    # The cartoon filter (A = 0.01 s², σ = 0.1 s), IK keeping the bones and the planted feet.
    result = trajex.exaggerate(take, amount=0.01, sigma="0.1s", keep_feet=True)
    j = take.joint_names.index(joint)
    before = take.positions(units="m")[:, j]  # frames × 3, metres
    after = result.take.positions(units="m")[:, j]
    time = [f * take.frame_time for f in range(take.frame_count)]

    figure, axes = plt.subplots(3, 1, sharex=True, figsize=(10, 7))
    for axis, name, b, a in zip(axes, "xyz", before.T, after.T):
        axis.plot(time, b, color="0.45", linestyle="--", label="as captured")
        axis.plot(time, a, color="#D55E00", label="exaggerated")
        axis.set_ylabel(f"{name} (m)")
    axes[0].legend(loc="upper right")
    axes[0].set_title(f"{joint} of {take_path.rsplit('/', 1)[-1]}: cartoon filter, "
                      f"A = 0.01 s², σ = 0.1 s, after IK")
    axes[-1].set_xlabel("time (s)")
    figure.tight_layout()
    figure.savefig(png, dpi=100)
    print(f"wrote {png}; tracking RMS {result.report['ik']['tracking_rms']:.3g} file units")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
