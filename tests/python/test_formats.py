"""sinew run --format csv|h5, --compress, --outputs, --sto/--no-sto, and sinew.read: run.h5
holds the very doubles the CSV files print, a chosen subset is the full file's columns, a bad
name is a usage error that writes nothing."""
import csv
import subprocess

import numpy as np
import pytest

import sinew

h5py = pytest.importorskip("h5py")

QUICK = ["limbs/planar_arm.xml", "--excitation", "limbs/planar_arm_excitation.csv", "--duration", "0.6"]
GROUPS = ("kinematics", "muscles", "afferents")


def run(root, sinew_bin, out, *extra):
    return subprocess.run([str(sinew_bin), "run", *QUICK, "--out", str(out), *extra], cwd=root,
                          capture_output=True, text=True)


def csv_text(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def both(root, sinew_bin, tmp_path_factory):
    base = tmp_path_factory.mktemp("formats")
    for name, extra in (("csv", ()), ("h5", ("--format", "h5")), ("gz", ("--format", "h5", "--compress"))):
        p = run(root, sinew_bin, base / name, *extra)
        assert p.returncode == 0, p.stderr
    return base


def same_double(a, b):
    """Bit for bit, but for the CSV's -0 printed as 0 (identical states, identical bytes)."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    return bool(np.all((a.view(np.uint64) == b.view(np.uint64)) | ((a == 0) & (b == 0))))


def test_every_csv_value_is_the_double_run_h5_holds(both):
    with h5py.File(both / "h5" / "run.h5", "r") as f:
        assert sorted(f) == sorted(GROUPS)
        for g in GROUPS:
            names, rows = csv_text(both / "csv" / f"{g}.csv")
            assert list(f[g]) == names  # the same columns, in the same order
            for k, n in enumerate(names):
                ds = f[g][n]
                assert ds.dtype == np.float64 and ds.chunks is not None and ds.compression is None
                assert ds.attrs["unit"]
                text = np.array([float(r[k]) for r in rows])
                assert same_double(text, ds[()]), f"{g}/{n}"
        assert f["kinematics"]["t"].attrs["unit"] == "s"
        assert f["kinematics"]["r_elbow_flex.q"].attrs["unit"] == "rad"
        assert f["muscles"]["BIClong.force"].attrs["unit"] == "N"
        assert f["afferents"]["BIClong.ia"].attrs["unit"] == "pps"
        a = f.attrs
        assert a["sinew_version"] == sinew.__version__
        assert a["limb"] == "limbs/planar_arm.xml" and a["excitation"] == "limbs/planar_arm_excitation.csv"
        assert a["dt"] == 1e-3 and a["duration"] == 0.6
        assert "init.r_elbow_flex" in a and "outputs" in a


def test_compressed_h5_holds_the_same_doubles_in_less_room(both):
    with h5py.File(both / "h5" / "run.h5", "r") as f, h5py.File(both / "gz" / "run.h5", "r") as z:
        for g in GROUPS:
            for n in f[g]:
                assert z[g][n].compression == "gzip" and z[g][n].shuffle
                assert same_double(f[g][n][()], z[g][n][()])
    assert (both / "gz" / "run.h5").stat().st_size < 0.9 * (both / "h5" / "run.h5").stat().st_size


def test_sto_defaults_csv_with_h5_without(both, root, sinew_bin, tmp_path):
    assert {p.name for p in (both / "csv").iterdir()} == {"kinematics.csv", "muscles.csv", "afferents.csv",
                                                          "kinematics.sto", "muscles.sto"}
    assert {p.name for p in (both / "h5").iterdir()} == {"run.h5"}
    p = run(root, sinew_bin, tmp_path / "nosto", "--no-sto")
    assert p.returncode == 0, p.stderr
    assert {x.name for x in (tmp_path / "nosto").iterdir()} == {"kinematics.csv", "muscles.csv", "afferents.csv"}
    for g in GROUPS:
        assert (tmp_path / "nosto" / f"{g}.csv").read_bytes() == (both / "csv" / f"{g}.csv").read_bytes()
    p = run(root, sinew_bin, tmp_path / "h5sto", "--format", "h5", "--sto")
    assert p.returncode == 0, p.stderr
    assert {x.name for x in (tmp_path / "h5sto").iterdir()} == {"run.h5", "kinematics.sto", "muscles.sto"}
    assert (tmp_path / "h5sto" / "muscles.sto").read_bytes() == (both / "csv" / "muscles.sto").read_bytes()


@pytest.mark.parametrize("fmt", ["csv", "h5"])
@pytest.mark.parametrize("outputs,named", [("q,nosuch", "'nosuch'"), ("zz*", "'zz*'"),
                                           ("BIClong.*,nomuscle.*", "'nomuscle.*'"), ("q,,ia", "empty")])
def test_outputs_bad_name_is_a_usage_error_writing_nothing(root, sinew_bin, tmp_path, fmt, outputs, named):
    out = tmp_path / "out"
    p = run(root, sinew_bin, out, "--format", fmt, "--outputs", outputs)
    assert p.returncode == 2
    assert "--outputs" in p.stderr and named in p.stderr
    assert not out.exists()


def test_outputs_subset_is_the_full_files_columns_byte_for_byte(both, root, sinew_bin, tmp_path):
    out = tmp_path / "sub"
    p = run(root, sinew_bin, out, "--outputs", "q,force,lce,ia,ib,BIClong.*,r_elbow_flex.qd")
    assert p.returncode == 0, p.stderr
    for g in GROUPS:
        names, rows = csv_text(out / f"{g}.csv")
        fnames, frows = csv_text(both / "csv" / f"{g}.csv")
        assert names[0] == "t" and len(rows) == len(frows)
        for n in names:
            assert n == "t" or n.endswith((".q", ".force", ".lce", ".ia", ".ib", ".r_elbow_flex.qd")) or \
                n.startswith("BIClong.") or n == "r_elbow_flex.qd", n
            k, fk = names.index(n), fnames.index(n)
            assert [r[k] for r in rows] == [r[fk] for r in frows], f"{g}/{n}"
        # the order of the full file, no column missed
        want = [n for n in fnames if n in names]
        assert names == want
    kin, _ = csv_text(out / "kinematics.csv")
    assert kin == ["t", "r_shoulder_elev.q", "r_elbow_flex.q", "r_elbow_flex.qd"] or \
        kin == ["t", "r_elbow_flex.q", "r_elbow_flex.qd", "r_shoulder_elev.q"]
    mus, _ = csv_text(out / "muscles.csv")
    assert "BIClong.vmt" in mus and "TRIlong.vmt" not in mus and "TRIlong.force" in mus
    # the .sto twins take the same columns
    sto = (out / "muscles.sto").read_text().split("endheader\n", 1)[1].split("\n", 1)[0].split("\t")
    assert sto == ["time"] + mus[1:]
    # and so does run.h5
    p = run(root, sinew_bin, tmp_path / "subh5", "--format", "h5", "--outputs", "q,force,lce,ia,ib,BIClong.*,r_elbow_flex.qd")
    assert p.returncode == 0, p.stderr
    with h5py.File(tmp_path / "subh5" / "run.h5", "r") as f:
        assert list(f["muscles"]) == mus


def test_outputs_of_one_table_leave_the_others_out(root, sinew_bin, tmp_path):
    p = run(root, sinew_bin, tmp_path / "q", "--outputs", "q", "--no-sto")
    assert p.returncode == 0, p.stderr
    assert {x.name for x in (tmp_path / "q").iterdir()} == {"kinematics.csv"}


def test_read_gives_the_same_arrays_from_both_formats(both):
    a, b, z = (sinew.read(both / k, pandas=False) for k in ("csv", "h5", "gz"))
    assert list(a) == list(b) == list(GROUPS)
    for g in GROUPS:
        assert list(a[g]) == list(b[g]) == list(z[g]) and list(a[g])[0] == "t"
        for n in a[g]:
            assert a[g][n].dtype == np.float64 and a[g][n].shape == b[g][n].shape
            assert same_double(a[g][n], b[g][n]) and same_double(b[g][n], z[g][n]), f"{g}/{n}"


def test_read_pandas_when_present(both):
    pd = pytest.importorskip("pandas")
    t = sinew.read(both / "h5")
    assert isinstance(t["muscles"], pd.DataFrame) and "BIClong.force" in t["muscles"].columns


def test_read_pandas_branch_without_pandas_installed(both, monkeypatch):
    # Debian 12's test machines have no pandas: a stand-in module checks what the branch hands
    # it (each table's columns, in order, the arrays themselves), and that pandas=True asks for
    # the real one when it is absent
    import sys
    import types

    class Frame:
        def __init__(self, cols):
            self.cols = cols

    fake = types.ModuleType("pandas")
    fake.DataFrame = Frame
    monkeypatch.setitem(sys.modules, "pandas", fake)
    want = sinew.read(both / "h5", pandas=False)
    got = sinew.read(both / "h5")
    assert list(got) == list(want)
    for g in want:
        assert isinstance(got[g], Frame) and list(got[g].cols) == list(want[g])
        assert all(same_double(got[g].cols[n], want[g][n]) for n in want[g])
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas then raises ImportError
    with pytest.raises(ImportError):
        sinew.read(both / "csv", pandas=True)
    assert isinstance(sinew.read(both / "csv")["kinematics"], dict)


def test_read_of_a_folder_without_tables(tmp_path):
    with pytest.raises(FileNotFoundError, match="no run.h5"):
        sinew.read(tmp_path)


def test_run_cli_and_recorder_take_the_format_and_outputs(root, arm, tmp_path):
    lim = str(root / "limbs" / "planar_arm.xml")
    sinew.run_cli(lim, out_dir=tmp_path / "a", duration=0.05, format="h5", outputs=["q", "BIClong.force"])
    t = sinew.read(tmp_path / "a", pandas=False)
    assert list(t) == ["kinematics", "muscles"] and list(t["muscles"]) == ["t", "BIClong.force"]
    with pytest.raises(sinew.LoadError, match="'nope'"):
        sinew.run_cli(lim, out_dir=tmp_path / "b", duration=0.05, outputs="nope")
    assert not (tmp_path / "b").exists()
    with pytest.raises(ValueError, match="format"):
        sinew.run_cli(lim, out_dir=tmp_path / "c", duration=0.05, format="xlsx")
    with sinew.Data(arm) as d:
        with sinew.Recorder(d, tmp_path / "r", sinew.KINEMATICS | sinew.AFFERENTS | sinew.H5, outputs="ia") as r:
            for _ in range(5):
                r.row()
                d.step()
        with pytest.raises(sinew.LoadError, match="'BIClong.q'"):
            sinew.Recorder(d, tmp_path / "s", outputs="BIClong.q")
    t = sinew.read(tmp_path / "r", pandas=False)
    assert list(t) == ["afferents"] and len(t["afferents"]["t"]) == 5
    assert not (tmp_path / "s").exists()


def test_h5_names_the_overrides(sinew_bin, root, tmp_path):
    """run.h5's attributes hold each --set-param override, so the file alone says how it was made."""
    out = tmp_path / "o"
    r = subprocess.run([str(sinew_bin), "run", "limbs/planar_arm.xml", "--set-param", "BIClong.l0t=0.21",
                        "--set-param", "r_elbow_flex.damping=0.5", "--duration", "0.01", "--format", "h5",
                        "--out", str(out)], cwd=root, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with h5py.File(out / "run.h5", "r") as f:
        got = {k: float(f.attrs[k]) for k in f.attrs if k.startswith("set_param.")}
    assert got == {"set_param.BIClong.l0t": 0.21, "set_param.r_elbow_flex.damping": 0.5}
