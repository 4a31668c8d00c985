#!/usr/bin/env python3
"""Convert the hazard dataset's pickle into hazsim's dataset JSON (stdlib only, no numpy).

Usage: import_dataset.py PICKLE [--out FILE]

`hazsim data import` runs this script and turns its JSON into the HDF5 file every other part of
hazsim reads; nothing else reads the pickle. A pickle can run arbitrary code when loaded, so the
unpickler below resolves exactly two globals, numpy's scalar constructor and numpy.dtype, to
stand-ins that decode the raw bytes of a scalar, and refuses every other global.

On bad input it prints one line "FILE: problem" to stderr and exits with status 2.
"""

import io
import math
import pickle
import struct
import sys

from pickle_tool import BadInput, check_opcodes, main

JSON_FORMAT = "hazsim-dataset-json"
JSON_VERSION = 1
LEVELS = 5
SPLITS = ("train", "val", "test")
IMAGE_FIELDS = ("Danger Level", "Keywords", "img_path", "mode", "entropy", "median", "Language", "category")


class NumpyDtype:
    """Stands in for numpy.dtype: remembers the type code ('f8', 'i8', ...) and byte order."""

    def __init__(self, code, align=False, copy=False):
        if not isinstance(code, str):
            raise BadInput("numpy dtype with a non-text type code")
        self.code = code
        self.byteorder = "="

    def __setstate__(self, state):
        # numpy pickles a dtype's state as (version, byteorder, ...).
        if not isinstance(state, tuple) or len(state) < 2 or state[1] not in ("<", ">", "=", "|"):
            raise BadInput("numpy dtype with an unexpected state")
        self.byteorder = state[1]


# numpy type code -> struct format character
_STRUCT_CODES = {"f8": "d", "f4": "f", "i8": "q", "i4": "i", "i2": "h", "i1": "b",
                 "u8": "Q", "u4": "I", "u2": "H", "u1": "B", "b1": "?"}


def numpy_scalar(dtype, raw):
    """Stands in for numpy.core.multiarray.scalar(dtype, bytes): decodes the value."""
    if not isinstance(dtype, NumpyDtype) or not isinstance(raw, bytes):
        raise BadInput("numpy scalar with unexpected arguments")
    code = dtype.code.lstrip("<>=|")
    if code not in _STRUCT_CODES:
        raise BadInput(f"numpy scalar of unsupported type '{dtype.code}'")
    order = "<" if dtype.byteorder in ("<", "|", "=") else ">"
    fmt = order + _STRUCT_CODES[code]
    if len(raw) != struct.calcsize(fmt):
        raise BadInput(f"numpy scalar of type '{dtype.code}' with {len(raw)} bytes")
    return struct.unpack(fmt, raw)[0]


ALLOWED_GLOBALS = {
    ("numpy.core.multiarray", "scalar"): numpy_scalar,
    ("numpy._core.multiarray", "scalar"): numpy_scalar,  # the same function's numpy 2 name
    ("numpy", "dtype"): NumpyDtype,
}


class RestrictedUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        try:
            return ALLOWED_GLOBALS[(module, name)]
        except KeyError:
            raise BadInput(f"refusing to load global '{module}.{name}' (only numpy scalars are allowed)") from None


def load_pickle(data):
    check_opcodes(data)
    try:
        return RestrictedUnpickler(io.BytesIO(data)).load()
    except BadInput:
        raise
    except (EOFError, pickle.UnpicklingError, ValueError, TypeError, IndexError, KeyError,
            AttributeError, struct.error, MemoryError) as error:
        raise BadInput(f"truncated or corrupt pickle ({type(error).__name__}: {error})") from None


def as_int(value, where):
    if isinstance(value, bool) or not isinstance(value, int):
        raise BadInput(f"{where}: expected an integer, got {type(value).__name__}")
    return value


def as_float(value, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadInput(f"{where}: expected a number, got {type(value).__name__}")
    if not math.isfinite(value):
        raise BadInput(f"{where}: not a finite number")
    return float(value)


def convert_image(movie, scene, key, entry):
    where = f"{movie}/{scene}/{key}"
    if not isinstance(entry, dict):
        raise BadInput(f"{where}: expected a dict of image fields")
    missing = [field for field in IMAGE_FIELDS if field not in entry]
    if missing:
        raise BadInput(f"{where}: missing field '{missing[0]}'")
    votes = entry["Danger Level"]
    if not isinstance(votes, (list, tuple)) or len(votes) != LEVELS:
        raise BadInput(f"{where}: 'Danger Level' must hold {LEVELS} vote counts")
    votes = [as_int(v, f"{where}: 'Danger Level'") for v in votes]
    split = entry["category"]
    if split not in SPLITS:
        raise BadInput(f"{where}: unknown category {split!r}")
    img_path = entry["img_path"]
    if not isinstance(img_path, str) or not img_path:
        raise BadInput(f"{where}: 'img_path' must be text")
    language = []
    for position, pair in enumerate(entry["Language"]):
        if not isinstance(pair, (list, tuple)) or len(pair) != 2 or not isinstance(pair[0], str):
            raise BadInput(f"{where}: 'Language'[{position}] must be a (keyword, rating) pair")
        language.append([pair[0], as_int(pair[1], f"{where}: 'Language'[{position}]")])
    return {
        "movie": movie, "scene": scene, "key": str(key), "img_path": img_path, "split": split,
        "votes": votes, "mode": as_int(entry["mode"], f"{where}: 'mode'"),
        "entropy": as_float(entry["entropy"], f"{where}: 'entropy'"),
        "median": as_float(entry["median"], f"{where}: 'median'"),
        "language": language,
    }


def convert(tree, source_sha256):
    if not isinstance(tree, dict):
        raise BadInput("expected a dict of movies at the top level")
    images = []
    for movie, scenes in tree.items():
        if not isinstance(scenes, dict):
            raise BadInput(f"{movie}: expected a dict of scenes")
        for scene, entries in scenes.items():
            if not isinstance(entries, dict):
                raise BadInput(f"{movie}/{scene}: expected a dict of images")
            for key, entry in entries.items():
                images.append(convert_image(str(movie), str(scene), key, entry))
    return {"format": JSON_FORMAT, "version": JSON_VERSION, "source_sha256": source_sha256, "images": images}


if __name__ == "__main__":
    sys.exit(main(sys.argv, "import_dataset.py",
                  lambda data, sha256, _source: convert(load_pickle(data), sha256)))
