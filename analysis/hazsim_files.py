"""Opening hazsim's HDF5 outputs from Python: layout checks and default locations.

Every hazsim file carries root attributes `filetype` and `version` (docs/data-formats.md); a
reader refuses anything else with one line naming the file, as the C++ side does.
"""

import os
import sys

import h5py


class LayoutError(Exception):
    """A file that is missing or not of the expected hazsim layout."""


def open_layout(path, filetype, version):
    """Opens `path` read-only after checking its `filetype` and `version` attributes."""
    if not os.path.exists(path):
        raise LayoutError(f"{path}: no such file")
    try:
        handle = h5py.File(path, "r")
    except OSError as error:
        raise LayoutError(f"{path}: not an HDF5 file ({error})") from None
    found_type = handle.attrs.get("filetype")
    found_version = handle.attrs.get("version")
    if isinstance(found_type, bytes):
        found_type = found_type.decode()
    if found_type != filetype or found_version != version:
        handle.close()
        raise LayoutError(f"{path}: is '{found_type}' version {found_version}, expected '{filetype}' version {version}")
    return handle


def text_attribute(handle, name, default=""):
    """A string attribute as str (h5py returns str or bytes depending on how it was written)."""
    value = handle.attrs.get(name, default)
    return value.decode() if isinstance(value, bytes) else str(value)


# The repository: this file's directory is its analysis/ folder.
REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def description(doc):
    """A script's --help description: the first paragraph of its docstring, whole (its lines
    joined), not its first line."""
    return " ".join(doc.strip().split("\n\n")[0].split())


def results_directory():
    """`$HAZSIM_RESULTS`, else `results` in the repository (or an install's share/hazsim),
    whatever the working directory: core/paths.hpp's rule, results in hazsim's home."""
    return os.environ.get("HAZSIM_RESULTS") or os.path.join(REPOSITORY, "results")


def perception_directory():
    """`<results>/perception`: the perception caches and tables."""
    return os.path.join(results_directory(), "perception")


def save_figure(figure, out, dpi=130):
    """Writes the figure as a PNG that appears whole or not at all (written beside, then renamed)."""
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    temporary = out + ".tmp.png"
    figure.savefig(temporary, dpi=dpi)
    os.replace(temporary, out)


def run(main):
    """Runs `main()`; a LayoutError becomes one line on stderr and exit status 2."""
    try:
        main()
    except LayoutError as error:
        print(f"{os.path.basename(sys.argv[0])}: error: {error}", file=sys.stderr)
        sys.exit(2)
