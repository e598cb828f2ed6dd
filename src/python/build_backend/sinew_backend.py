"""A PEP 517 build backend for the sinew package, standard library only (pip installs it
offline: no setuptools download). The wheel holds src/python/sinew/*.py and libsinew-sim.so
(beside the modules, where sinew._lib looks first). The library comes from $SINEW_BUILD_DIR,
else the repository's build/ folder, else a CMake build of the target sinew_sim made here.
The version is the library's (CMakeLists.txt's project VERSION)."""

import base64
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
PKG_ROOT = os.path.dirname(HERE)                      # src/python
REPO = os.path.dirname(os.path.dirname(PKG_ROOT))     # the repository
LIB = "libsinew-sim.so"


def _version():
    with open(os.path.join(REPO, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(sinew VERSION ([0-9.]+)", f.read())
    if not m:
        raise RuntimeError("sinew: no 'project(sinew VERSION ...)' in CMakeLists.txt")
    return m.group(1)


def _library(work):
    for d in (os.environ.get("SINEW_BUILD_DIR"), os.path.join(REPO, "build")):
        if d and os.path.isfile(os.path.join(d, LIB)):
            return os.path.join(d, LIB)
    build = os.path.join(work, "cmake-build")
    print("sinew: no built libsinew-sim found; building it with CMake in " + build, file=sys.stderr)
    subprocess.run(["cmake", "-S", REPO, "-B", build, "-DCMAKE_BUILD_TYPE=Release"], check=True,
                   stdout=sys.stderr)
    subprocess.run(["cmake", "--build", build, "--target", "sinew_sim", "-j", str(os.cpu_count() or 1)],
                   check=True, stdout=sys.stderr)
    return os.path.join(build, LIB)


def _tag():
    import sysconfig
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "py3", "none", plat


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _metadata(version):
    return (f"Metadata-Version: 2.1\nName: sinew\nVersion: {version}\n"
            "Summary: Limbs driven by Virtual Muscle musculotendon models\nRequires-Python: >=3.9\n"
            "Requires-Dist: numpy\n")


def _files(work):
    """(name in the wheel, bytes) of every file the package ships."""
    src = os.path.join(PKG_ROOT, "sinew")
    out = []
    for name in sorted(os.listdir(src)):
        if name.endswith(".py") and name != "_paths.py":
            with open(os.path.join(src, name), "rb") as f:
                out.append(("sinew/" + name, f.read()))
    with open(_library(work), "rb") as f:
        out.append(("sinew/" + LIB, f.read()))
    return out


def _write_wheel(wheel_directory, editable=False):
    version = _version()
    py, abi, plat = _tag()
    dist = f"sinew-{version}.dist-info"
    name = f"sinew-{version}-{py}-{abi}-{plat}.whl"
    with tempfile.TemporaryDirectory() as work:
        files = _files(work)
        files.append((f"{dist}/METADATA", _metadata(version).encode()))
        files.append((f"{dist}/WHEEL", (f"Wheel-Version: 1.0\nGenerator: sinew_backend\nRoot-Is-Purelib: false\n"
                                         f"Tag: {py}-{abi}-{plat}\n").encode()))
        record = [_record_line(n, d) for n, d in files] + [f"{dist}/RECORD,,"]
        files.append((f"{dist}/RECORD", ("\n".join(record) + "\n").encode()))
        path = os.path.join(wheel_directory, name)
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            for n, d in files:
                info = zipfile.ZipInfo(n, date_time=(1980, 1, 1, 0, 0, 0))  # reproducible bytes
                info.external_attr = (0o755 if n.endswith(".so") else 0o644) << 16
                info.compress_type = zipfile.ZIP_DEFLATED
                z.writestr(info, d)
    return name


# PEP 517 hooks
def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    dist = f"sinew-{_version()}.dist-info"
    os.makedirs(os.path.join(metadata_directory, dist), exist_ok=True)
    with open(os.path.join(metadata_directory, dist, "METADATA"), "w", encoding="utf-8") as f:
        f.write(_metadata(_version()))
    return dist


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    return _write_wheel(wheel_directory)


def build_sdist(sdist_directory, config_settings=None):
    raise RuntimeError("sinew: no sdist; install from the repository (pip install ./src/python)")
