"""What hazsim's pickle converters share (import_dataset.py, igraph_pickle_to_map.py): read a
pickle file, turn it into a JSON document, print it (or write it with --out), and report bad input
as one line "FILE: problem" with exit status 2 — the line hazsim passes on as its error."""

import hashlib
import json
import os
import pickletools
import sys


class BadInput(Exception):
    """An input problem, reported as one line."""


# The memo opcodes: CPython's unpickler sizes its memo to the largest index it is told to store,
# so one BINPUT of 10⁹ in a corrupt file asks for gigabytes before anything is refused.
_MEMO_PUTS = {"PUT", "BINPUT", "LONG_BINPUT"}


def check_opcodes(data):
    """Walks the pickle's opcodes without running any (pickletools.genops) and refuses what would
    make the unpickler allocate without bound: a memo index or a length beyond the file's size
    (a real pickle numbers its memo entries from 0 and holds every byte it declares)."""
    try:
        for opcode, argument, _ in pickletools.genops(data):
            if opcode.name in _MEMO_PUTS and isinstance(argument, int) and argument > len(data):
                raise BadInput(f"truncated or corrupt pickle (memo index {argument} in a file of {len(data)} bytes)")
            if opcode.name == "FRAME" and argument > len(data):
                raise BadInput(f"truncated or corrupt pickle (a frame of {argument} bytes in a file of {len(data)})")
    except BadInput:
        raise
    except Exception as error:  # an unknown opcode, a truncated argument: genops says which
        raise BadInput(f"truncated or corrupt pickle ({type(error).__name__}: {error})") from None


def main(argv, name, convert):
    """`name PICKLE [--out FILE]`: convert(data, sha256, path) gives the document."""
    args = argv[1:]
    out = None
    if len(args) == 3 and args[1] == "--out":
        out = args[2]
        args = args[:1]
    if len(args) != 1:
        print(f"usage: {name} PICKLE [--out FILE]", file=sys.stderr)
        return 2
    source = args[0]
    try:
        try:
            with open(source, "rb") as stream:
                data = stream.read()
        except OSError as error:
            raise BadInput(error.strerror or str(error)) from None
        if not data:
            raise BadInput("empty file")
        document = convert(data, hashlib.sha256(data).hexdigest(), source)
    except BadInput as error:
        print(f"{source}: {error}", file=sys.stderr)
        return 2
    text = json.dumps(document, ensure_ascii=False, separators=(",", ":"))
    if out is None:
        sys.stdout.write(text)
        return 0
    temporary = f"{out}.tmp-{os.getpid()}"
    with open(temporary, "w", encoding="utf-8") as stream:
        stream.write(text)
    os.replace(temporary, out)
    return 0
