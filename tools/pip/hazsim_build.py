"""hazsim's own PEP 517 build backend, so that `python3 -m pip install .` works from a checkout
with Debian's pip and no package index: it needs nothing to be installed first (pyproject.toml's
`requires = []`), builds the C++ library, the CLI and the Python module with CMake (reusing the
checkout's configured `build/` when there is one, else configuring `build-pip/`), installs them
into a staging prefix and packs that into a wheel by hand (the wheel format is a zip with three
metadata files; PEP 427).

In the wheel: the package `hazsim/` (its Python files, `_hazsim*.so` and the CLI's Python host), the CLI as a script
(`<venv>/bin/hazsim`), and as data `lib/libhazsim.so.0` and `share/hazsim/` (the scenarios, the
analysis scripts, the docs, the dataset importer), which land in the venv's prefix, where the
installed library finds them (core/paths.hpp) and the CLI and the module find the library (their
run paths, `$ORIGIN/../lib` and `$ORIGIN/../../..`). The plug-in API's headers and CMake package
are not in the wheel: build planners against `cmake --install`.

Set HAZSIM_BUILD_DIR to build in another directory, and HAZSIM_WHEEL_AS_BUILT=1 to pack that
directory as it is, without building (the tests do: a build while the suite runs could relink the
library under the other tests)."""

import base64
import hashlib
import os
import re
import stat
import subprocess
import sys
import sysconfig
import tempfile
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NAME = "hazsim"
SUMMARY = "Risk-aware escape planning in hazardous buildings: perception, fusion and Monte Carlo missions"


def version():
    """The CMake project's version: one number, kept in one place."""
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as handle:
        found = re.search(r"project\(hazsim VERSION ([0-9.]+)", handle.read())
    if not found:
        raise RuntimeError("CMakeLists.txt: no `project(hazsim VERSION …)`")
    return found.group(1)


def build_directory():
    explicit = os.environ.get("HAZSIM_BUILD_DIR")
    if explicit:
        return explicit
    default = os.path.join(ROOT, "build")
    return default if os.path.exists(os.path.join(default, "CMakeCache.txt")) else os.path.join(ROOT, "build-pip")


def run(command):
    print("hazsim build:", " ".join(command), file=sys.stderr)
    subprocess.run(command, check=True, stdout=sys.stderr)


def build_and_stage(staging):
    build = build_directory()
    if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
        run(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DHAZSIM_BUILD_TESTS=OFF",
             "-DHAZSIM_BUILD_BENCHMARKS=OFF", f"-DHAZSIM_PYTHON={sys.executable}"])
    if os.environ.get("HAZSIM_WHEEL_AS_BUILT") != "1":
        run(["cmake", "--build", build, "--target", "hazsim_cli", "hazsim_python", "--parallel",
             str(os.cpu_count() or 1)])
    # Only what the wheel takes is installed: the library, the CLI, the module, share/hazsim.
    run(["cmake", "--install", build, "--prefix", staging])


def tag():
    """cpXY-cpXY-<platform>: the module is compiled for this interpreter and this machine."""
    python = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{python}-{python}-{platform}"


def wheel_files(staging):
    """(path in the wheel, file on disk) for everything the wheel holds, in a fixed order."""
    data = f"{NAME}-{version()}.data"
    files = []
    package = None
    for directory, _, names in os.walk(staging):
        if os.path.basename(directory) == "hazsim" and any(n.startswith("_hazsim") for n in names):
            package = directory
    if package is None:
        raise RuntimeError(f"{staging}: the install holds no hazsim/_hazsim*.so (was the Python module built?)")
    for name in sorted(os.listdir(package)):
        # The module, and the Python host the CLI loads for --python (session/python_planners.hpp).
        if name.endswith(".py") or name.startswith("_hazsim") or name == "libhazsim_python_host.so":
            files.append((f"hazsim/{name}", os.path.join(package, name)))
    files.append((f"{data}/scripts/hazsim", os.path.join(staging, "bin", "hazsim")))
    # The build tree's library, byte for byte (the install rewrites its run path): its SHA-256 is
    # part of every sweep's inputs key, so the installed package gives the checkout's results.h5.
    # The file behind the soname link: a wheel holds no links, and the CLI and module ask for the soname.
    library = os.path.realpath(os.path.join(build_directory(), "libhazsim.so.0"))
    if not os.path.isfile(library):
        raise RuntimeError(f"{build_directory()}: no libhazsim.so.0 (was the library built?)")
    files.append((f"{data}/data/lib/libhazsim.so.0", library))
    share = os.path.join(staging, "share", "hazsim")
    for directory, subdirectories, names in os.walk(share):
        subdirectories.sort()
        for name in sorted(names):
            path = os.path.join(directory, name)
            files.append((f"{data}/data/share/hazsim/{os.path.relpath(path, share)}", path))
    return files


def record_line(name, content):
    digest = base64.urlsafe_b64encode(hashlib.sha256(content).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(content)}"


def metadata():
    return "\n".join([
        "Metadata-Version: 2.1", f"Name: {NAME}", f"Version: {version()}", f"Summary: {SUMMARY}",
        "License: MIT", "Requires-Python: >=3.11", "Requires-Dist: numpy", "Requires-Dist: pandas", "",
    ])


def write_wheel(wheel_directory, files):
    info = f"{NAME}-{version()}.dist-info"
    name = f"{NAME}-{version()}-{tag()}.whl"
    path = os.path.join(wheel_directory, name)
    records = []
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as wheel:
        def add(arcname, content, executable=False):
            entry = zipfile.ZipInfo(arcname, date_time=(2026, 1, 1, 0, 0, 0))  # the same bytes every build
            # A regular file's type bits too: pip makes a file executable only when they say so.
            entry.external_attr = (stat.S_IFREG | (0o755 if executable else 0o644)) << 16
            entry.compress_type = zipfile.ZIP_DEFLATED
            wheel.writestr(entry, content)
            records.append(record_line(arcname, content))

        for arcname, source in files:
            with open(source, "rb") as handle:
                add(arcname, handle.read(), executable=os.access(source, os.X_OK))
        add(f"{info}/METADATA", metadata().encode())
        add(f"{info}/WHEEL", f"Wheel-Version: 1.0\nGenerator: hazsim_build\nRoot-Is-Purelib: false\nTag: {tag()}\n"
            .encode())
        add(f"{info}/top_level.txt", b"hazsim\n")
        record = "\n".join(records + [f"{info}/RECORD,,"]) + "\n"
        entry = zipfile.ZipInfo(f"{info}/RECORD", date_time=(2026, 1, 1, 0, 0, 0))
        entry.external_attr = (stat.S_IFREG | 0o644) << 16
        wheel.writestr(entry, record)
    return name


# PEP 517 hooks.

def get_requires_for_build_wheel(config_settings=None):
    return []


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    with tempfile.TemporaryDirectory(prefix="hazsim-wheel-") as staging:
        build_and_stage(staging)
        return write_wheel(wheel_directory, wheel_files(staging))
