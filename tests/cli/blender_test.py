"""trajex's bodies opened in Blender (Debian's blender, run in the background) as its users open
them: a glTF with bodies imported and played — each body skinned to its armature, following its
bones over the whole take — and a surface exaggeration's OBJ and Point Cache 2 set up with
Blender's Mesh Cache modifier, playing exactly the surface trajex wrote. Without Blender the
tests are skipped, except under CI (scripts/test installs it)."""

import json
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from trajex_cli import PROJECT_DATA, in_ci, real_data, trajex

SCRIPTS = Path(__file__).resolve().parent.parent / "blender"


def blender(script, *args):
    program = shutil.which("blender")
    if not program:
        if in_ci():
            pytest.fail("blender not found; CI must have it (scripts/setup-deps --test)")
        pytest.skip("blender not found (apt-get install blender)")
    done = subprocess.run(
        [program, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
         str(SCRIPTS / script), "--", *map(str, args)],
        capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    line = next(l for l in done.stdout.splitlines() if l.startswith("RESULT "))
    return json.loads(line[len("RESULT "):])


@pytest.fixture
def out():
    with tempfile.TemporaryDirectory(prefix="trajex-blender-") as d:
        yield Path(d)


def test_a_punchs_body_imports_and_follows_its_bones(out):
    trajex("convert", real_data() / "asf-amc/02/02_05.amc", "--body", "-o", out / "punch.glb")
    result = blender("gltf_body.py", out / "punch.glb")
    (body,) = result["bodies"]
    assert body["armature"] == "punch"  # named after the file, as the figure is
    assert body["vertices"] > 2500 and body["faces"] > 5000
    assert 1.5 < body["height_m"] < 1.9
    # The whole take (Blender resamples 1,854 frames at 120 fps to its 24).
    assert result["last_frame"] > 360 and body["frames_checked"] >= 40
    assert body["farthest_change"] < 0.10


def test_a_scenes_adult_and_child_import_with_bodies_of_their_own(out):
    trajex("compose", PROJECT_DATA / "scenes/walk_with_child.json", "--body", "-o", out / "s.glb")
    result = blender("gltf_body.py", out / "s.glb")
    bodies = {b["name"]: b for b in result["bodies"]}
    assert set(bodies) == {"adult body", "child body"}
    assert bodies["adult body"]["armature"] == "adult"
    assert bodies["child body"]["armature"] == "child"
    assert bodies["child body"]["height_m"] < 0.7 * bodies["adult body"]["height_m"]
    for b in bodies.values():
        assert b["farthest_change"] < 0.10


def test_the_mesh_cache_modifier_plays_the_surface_trajex_wrote(out):
    walk = PROJECT_DATA / "demo/walk.bvh"
    args = ["--surface", "--amount", "0.03", "--frames", "100:300"]
    trajex("exaggerate", walk, *args, "-o", out / "s.pc2", "--mesh", out / "s.obj")
    trajex("exaggerate", walk, *args, "-o", out / "s.npy")
    expected = np.load(out / "s.npy")
    result = blender("surface_cache.py", out / "s.obj", out / "s.pc2", 100, 100, 180, 300)
    assert result["vertices"] == expected.shape[1]
    for frame, points in result["frames"].items():
        trajex_y_up = expected[int(frame) - 100]
        # Blender is Z up: the OBJ importer turns the object, trajex's y becomes Blender's z.
        blender_z_up = np.stack([trajex_y_up[:, 0], -trajex_y_up[:, 2], trajex_y_up[:, 1]], 1)
        np.testing.assert_allclose(np.array(points), blender_z_up, atol=1e-5)
