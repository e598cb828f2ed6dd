"""The renderer from Python: a frame drawn for a data is the command's frame of the same run
and instant, pixel for pixel (the PNG bytes, and the pixels decoded from them); movies are
written whole (with their moov index) or not at all; replay_cli films as sinew replay."""
import struct
import subprocess
import zlib

import numpy as np
import pytest

import sinew


def decode_png(path):
    """RGBA pixels (H, W, 4) of an 8-bit RGBA, non-interlaced PNG (what sinew writes), by
    zlib and the PNG row filters; no imaging library."""
    b = path.read_bytes()
    assert b[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", None
    while pos < len(b):
        n, kind = struct.unpack(">I4s", b[pos:pos + 8])
        body = b[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, color, interlace) == (8, 6, 0)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(h, 1 + 4 * w)
    out = np.zeros((h, 4 * w), dtype=np.int32)
    prev = np.zeros(4 * w, dtype=np.int32)
    for y in range(h):
        f, row = raw[y, 0], raw[y, 1:].astype(np.int32)
        if f == 0:
            cur = row
        elif f == 1:  # Sub: each byte plus the one 4 to its left, per channel a running sum
            cur = np.cumsum(row.reshape(w, 4), axis=0).reshape(-1) % 256
        elif f == 2:  # Up
            cur = (row + prev) % 256
        else:  # Average, Paeth: byte by byte
            cur = np.zeros_like(row)
            for x in range(4 * w):
                a = cur[x - 4] if x >= 4 else 0
                c = prev[x - 4] if x >= 4 else 0
                bb = prev[x]
                if f == 3:
                    cur[x] = (row[x] + (a + bb) // 2) % 256
                else:
                    p = a + bb - c
                    pa, pb, pc = abs(p - a), abs(p - bb), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else bb if pb <= pc else c
                    cur[x] = (row[x] + pred) % 256
        out[y] = cur
        prev = cur
    return out.astype(np.uint8).reshape(h, w, 4)


@pytest.fixture(scope="module")
def cli_frames(root, sinew_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_frames")
    subprocess.run([str(sinew_bin), "run", "limbs/planar_arm.xml", "--excitation", "limbs/planar_arm_excitation.csv",
                    "--duration", "0.1", "--frames", "--fps", "30", "--out", str(out)],
                   cwd=str(root), check=True, capture_output=True)
    return out / "frames"


def test_frames_equal_the_commands(root, arm, cli_frames, tmp_path):
    """Frame 0 (t = 0) and frame 3 (t = 0.1 s, step 100) of sinew run --frames --fps 30."""
    with sinew.Data(arm) as d, sinew.Renderer(arm, 640, 480, camera="planar_arm") as r:
        assert r.camera.endswith("renders/planar_arm.cam")
        d.load_excitation(str(root / "limbs" / "planar_arm_excitation.csv"))
        for frame, steps in ((0, 0), (3, 100)):
            d.step(steps - int(round(d.time / d.dt)))
            mine = tmp_path / f"py_{frame}.png"
            r.save_png(d, mine)
            theirs = cli_frames / f"{frame:06d}.png"
            assert mine.read_bytes() == theirs.read_bytes(), frame
            px = decode_png(theirs)
            rgb = r.render(d)
            assert rgb.shape == (480, 640, 3) and rgb.dtype == np.uint8 and rgb.flags.c_contiguous
            np.testing.assert_array_equal(rgb, px[:, :, :3])
            np.testing.assert_array_equal(r.render_rgba(d), px)
            assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 10  # a drawing, not a blank
        # the two instants differ (the arm moved, the time stamp changed)
        assert (tmp_path / "py_0.png").read_bytes() != (tmp_path / "py_3.png").read_bytes()


def test_camera_presets_and_errors(root, arm, tmp_path, monkeypatch):
    # None: the limb's own preset (the command's default); a path as given
    assert sinew.camera_file(arm).endswith("renders/planar_arm.cam")
    cam = str(root / "renders" / "planar_arm.cam")
    assert sinew.camera_file(arm, cam) == cam
    monkeypatch.chdir(tmp_path)  # found from the limb file's folder, not only the current one
    monkeypatch.delenv("SINEW_ROOT", raising=False)
    assert sinew.camera_file(arm) == cam
    with pytest.raises(sinew.Error, match="no_such"):
        sinew.Renderer(arm, camera="no_such")
    with pytest.raises(sinew.Error, match=r"frame size 8x480"):
        sinew.Renderer(arm, 8, 480)
    cat = sinew.load(str(root / "limbs" / "cat_hindlimb.xml"))
    with sinew.Renderer(arm, 64, 48) as r, sinew.Data(cat) as dc:
        with pytest.raises(sinew.Error, match="another model"):
            r.render(dc)
    with pytest.raises(sinew.Error, match="closed"):
        r.render(dc)


def _has_moov(path):
    return b"moov" in path.read_bytes()


def test_movie_writer(arm, tmp_path):
    path = tmp_path / "arm.mp4"
    with sinew.Data(arm) as d, sinew.Renderer(arm, 320, 240) as r:
        d.excitation[:] = 0.3
        with sinew.MovieWriter(path, fps=30) as mv:  # the size from the first frame
            for k in range(10):
                mv.write(r.render(d) if k % 2 else r.render_rgba(d))
                d.step(33)
                assert not path.exists()  # staged until the close
        assert mv.frames == 10 and (mv.width, mv.height) == (320, 240)
        assert path.stat().st_size > 1000 and _has_moov(path)
        # an exception inside the block leaves nothing
        bad = tmp_path / "bad.mp4"
        with pytest.raises(RuntimeError):
            with sinew.MovieWriter(bad, fps=30, width=320, height=240) as mv:
                mv.write(r.render(d))
                raise RuntimeError("stop")
        assert not bad.exists()
        with sinew.MovieWriter(tmp_path / "x.mp4", width=320, height=240) as mv:
            with pytest.raises(ValueError, match="the movie is 320x240, the frame 64x48"):
                mv.write(np.zeros((48, 64, 3), dtype=np.uint8))
            with pytest.raises(ValueError, match="uint8"):
                mv.write(np.zeros((240, 320, 3)))
            mv.write(r.render(d))
    with pytest.raises(sinew.Error, match="even size"):
        sinew.MovieWriter(tmp_path / "odd.mp4", width=321, height=240)
    assert not (tmp_path / "odd.mp4").exists()


def test_run_cli_films_with_the_default_preset(root, arm, cli_frames, tmp_path):
    res = sinew.run_cli(arm, out_dir=str(tmp_path / "o"), duration=0.1, fps=30, frames=True,
                        excitation=str(root / "limbs" / "planar_arm_excitation.csv"))
    assert res["frames"] == 4
    for k in range(4):
        name = f"{k:06d}.png"
        assert (tmp_path / "o" / "frames" / name).read_bytes() == (cli_frames / name).read_bytes()


def test_replay_cli_films_as_the_command(root, sinew_bin, arm, tmp_path):
    kin = tmp_path / "kin.csv"
    kin.write_text("t,r_shoulder_elev,r_elbow_flex\n0,0,30\n0.2,20,110\n")
    subprocess.run([str(sinew_bin), "replay", "limbs/planar_arm.xml", "--kinematics", str(kin), "--frames", "--movie",
                    "--fps", "25", "--size", "320x240", "--out", str(tmp_path / "cli")],
                   cwd=str(root), check=True, capture_output=True)
    res = sinew.replay_cli(arm, str(kin), out_dir=str(tmp_path / "py"), frames=True, movie=True, fps=25, width=320,
                           height=240)
    cli = sorted((tmp_path / "cli" / "frames").iterdir())
    py = sorted((tmp_path / "py" / "frames").iterdir())
    assert res["frames"] == len(py) == len(cli) == 6  # t = 0, 0.04, ..., 0.2
    for a, b in zip(py, cli):
        assert a.name == b.name and a.read_bytes() == b.read_bytes()
    assert _has_moov(tmp_path / "py" / "movie.mp4")
    assert (tmp_path / "py" / "muscles.csv").read_bytes() == (tmp_path / "cli" / "muscles.csv").read_bytes()
    # filming changes nothing else
    plain = sinew.replay_cli(arm, str(kin), out_dir=str(tmp_path / "plain"))
    assert plain["frames"] == 0
    assert (tmp_path / "plain" / "muscles.csv").read_bytes() == (tmp_path / "py" / "muscles.csv").read_bytes()


def test_overlays_equal_the_commands(root, sinew_bin, arm, tmp_path):
    """Renderer.overlay draws what sinew run --labels --panel --show draws (frame 0, t = 0);
    an unknown column is refused and the overlays stay as they were."""
    panel = "r_elbow_flex.q,BIClong.force,BIClong.ia"
    subprocess.run([str(sinew_bin), "run", "limbs/planar_arm.xml", "--excitation", "limbs/planar_arm_excitation.csv",
                    "--duration", "0.1", "--frames", "--fps", "30", "--labels", "--panel", panel, "--show", "ia",
                    "--out", str(tmp_path / "cli")], cwd=str(root), check=True, capture_output=True)
    with sinew.Data(arm) as d, sinew.Renderer(arm, 640, 480, camera="planar_arm") as r:
        d.load_excitation(str(root / "limbs" / "planar_arm_excitation.csv"))
        plain = r.render(d)
        with pytest.raises(sinew.Error, match="nope"):
            r.overlay(labels=True, panel="nope.q")
        np.testing.assert_array_equal(r.render(d), plain)
        r.overlay(labels=True, panel=panel.split(","), show="ia")
        r.save_png(d, tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli" / "frames" / "000000.png").read_bytes()
    assert not np.array_equal(decode_png(tmp_path / "py.png")[:, :, :3], plain)
