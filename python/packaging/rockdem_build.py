"""rockdem's PEP 517 build backend (pyproject.toml): `pip install .` builds the package with CMake.

It needs nothing from PyPI (only Debian's and npm's registries are reachable here, and Debian
12 has no scikit-build): the wheel is written with the standard library. The build itself needs
the Debian packages scripts/install-deps.sh lists; a missing one stops it by name.

The wheel holds the package (python/rockdem/*.py), its compiled half _rockdem*.so, the program
as rockdem/bin/rockdem (`python3 -m rockdem` and the `rockdem` script run it), and in
rockdem/data/ the bundled presets and the docs the reproduction copies beside its report.
"""
import base64
import hashlib
import os
import re
import stat
import subprocess
import sys
import sysconfig
import zipfile

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SUMMARY = "Rock as rigid disks bonded by elasto-plastic contact elements: lab tests, calibration, pictures"
DOCS = ("reproduction.md", "packing-results.md", "model.md")
WHEEL_DATE = (2026, 1, 1, 0, 0, 0)  # every entry's: the same sources give the same wheel


def _version():
    with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
        return re.search(r"project\(rockdem VERSION ([0-9.]+)", f.read()).group(1)


def _interpreter():
    # The Python the package is for: in pip's build environment sys.executable is a venv's
    # link; its real file names the interpreter (and a venv of Debian's python3 is Debian's).
    return os.path.realpath(getattr(sys, "_base_executable", sys.executable))


def _fail(message):
    print(f"rockdem: {message}", file=sys.stderr)
    sys.exit(1)


def _check_debian_packages():
    checked = subprocess.run([os.path.join(SOURCE, "scripts", "install-deps.sh"), "--check"], stderr=subprocess.PIPE, text=True)
    if checked.returncode != 0:
        _fail(f"pip cannot build rockdem here: {checked.stderr.strip()}")
    include = sysconfig.get_paths()["include"]
    if not os.path.isfile(os.path.join(include, "Python.h")):
        _fail(f"pip cannot build rockdem for {_interpreter()}: its headers are not in {include} (Python.h); "
              "for Debian's python3 they are the package python3-dev")


def _cached_interpreter(build):
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        found = re.search(r"^Python_EXECUTABLE:[A-Z]*=(.*)$", f.read(), re.M)
    return os.path.realpath(found.group(1)) if found else None


def _build_folder():
    """The source tree's build/ when it was configured for this Python (scripts/build.sh makes
    it for Debian's): only what changed is rebuilt. Another Python gets a build of its own."""
    main = os.path.join(SOURCE, "build")
    if os.path.isfile(os.path.join(main, "CMakeCache.txt")) and _cached_interpreter(main) == _interpreter():
        return main
    tag = sysconfig.get_config_var("EXT_SUFFIX").split(".")[1]
    return os.path.join(SOURCE, "build", f"pip-{tag}-{hashlib.sha256(_interpreter().encode()).hexdigest()[:8]}")


def _build():
    build = _build_folder()
    if not os.path.isfile(os.path.join(build, "CMakeCache.txt")):
        subprocess.run(["cmake", "-S", SOURCE, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DROCKDEM_TESTS=OFF",
                        f"-DPython_EXECUTABLE={_interpreter()}"], check=True, stdout=sys.stderr)
    subprocess.run(["cmake", "--build", build, "--target", "rockdem", "rockdem_python", "-j", str(os.cpu_count() or 1)],
                   check=True, stdout=sys.stderr)
    return os.path.join(build, "python", "rockdem")


def _tag():
    python = f"cp{sys.version_info.major}{sys.version_info.minor}"
    return f"{python}-{python}-{sysconfig.get_platform().replace('-', '_').replace('.', '_')}"


def _metadata():
    with open(os.path.join(SOURCE, "README.md")) as f:
        description = f.read()
    return (f"Metadata-Version: 2.1\nName: rockdem\nVersion: {_version()}\nSummary: {SUMMARY}\n"
            "Requires-Python: >=3.9\nDescription-Content-Type: text/markdown\n\n" + description)


def _package_files(package):
    """(path in the wheel, file on disk) for everything the wheel holds but its dist-info."""
    files = []
    for name in sorted(os.listdir(package)):
        path = os.path.join(package, name)
        if name.endswith(".py") or (name.startswith("_rockdem") and name.endswith(".so")):
            files.append((f"rockdem/{name}", os.path.realpath(path)))
    files.append(("rockdem/bin/rockdem", os.path.realpath(os.path.join(package, "bin", "rockdem"))))
    presets = os.path.join(SOURCE, "presets")
    for root, _, names in sorted(os.walk(presets)):
        for name in sorted(names):
            relative = os.path.relpath(os.path.join(root, name), presets)
            files.append((f"rockdem/data/presets/{relative}", os.path.join(root, name)))
    docs = os.path.join(SOURCE, "docs")
    files += [(f"rockdem/data/docs/{page}", os.path.join(docs, page)) for page in DOCS]
    files += [(f"rockdem/data/docs/figures/{name}", os.path.join(docs, "figures", name))
              for name in sorted(os.listdir(os.path.join(docs, "figures")))]
    return files


def _record_line(path, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{path},sha256={digest},{len(data)}\n"


def _dist_info():
    return f"rockdem-{_version()}.dist-info"


def _dist_info_files():
    return {
        "METADATA": _metadata(),
        "WHEEL": f"Wheel-Version: 1.0\nGenerator: rockdem_build\nRoot-Is-Purelib: false\nTag: {_tag()}\n",
        "entry_points.txt": "[console_scripts]\nrockdem = rockdem.__main__:main\n",
    }


# PEP 517 hooks.
def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    folder = os.path.join(metadata_directory, _dist_info())
    os.makedirs(folder, exist_ok=True)
    for name, text in _dist_info_files().items():
        with open(os.path.join(folder, name), "w") as f:
            f.write(text)
    return _dist_info()


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    _check_debian_packages()
    package = _build()
    name = f"rockdem-{_version()}-{_tag()}.whl"
    record = ""
    with zipfile.ZipFile(os.path.join(wheel_directory, name), "w", zipfile.ZIP_DEFLATED) as wheel:
        def add(path, data, executable=False):
            nonlocal record
            info = zipfile.ZipInfo(path, date_time=WHEEL_DATE)
            info.external_attr = (stat.S_IFREG | (0o755 if executable else 0o644)) << 16  # pip keeps the x bit of a regular file
            info.compress_type = zipfile.ZIP_DEFLATED
            wheel.writestr(info, data)
            record += _record_line(path, data)

        for path, disk in _package_files(package):
            with open(disk, "rb") as f:
                add(path, f.read(), executable=os.access(disk, os.X_OK) and not path.endswith(".py"))
        for file_name, text in _dist_info_files().items():
            add(f"{_dist_info()}/{file_name}", text.encode())
        record_path = f"{_dist_info()}/RECORD"
        wheel.writestr(zipfile.ZipInfo(record_path, date_time=WHEEL_DATE), record + f"{record_path},,\n")
    return name

