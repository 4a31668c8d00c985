#!/usr/bin/env python3
"""The include graph of libhazsim and the CLI, measured against the allowed order of folders.

hazsim's sources live in subsystem folders (docs/architecture.md). A file may include headers of
its own folder and of folders below it in the order below; an include of a header from a folder
above its own (or from a sibling on the same floor) is an "upward arrow" and is refused.

    tools/include_layers.py                 # report floors, the longest chain and any upward arrow
    tools/include_layers.py --check         # the same, exit status 1 when there is an upward arrow
    tools/include_layers.py --root OLD_TREE --folders-from .
                                            # measure another checkout (e.g. a flat, older layout),
                                            # placing each of its files in the folder that the file of
                                            # the same name has in this tree

"Floors" is the length of the longest chain of project includes, counting files: a header that
includes no project header stands on floor 1, and a file stands one floor above the highest file
it includes.
"""
import argparse
import re
import sys
from pathlib import Path

# The allowed order, lowest first. Folders on one line are siblings: neither may include the other.
ORDER = [
    ["core"],
    ["io"],
    ["data"],
    ["map"],
    ["perception", "hazard"],
    ["fusion"],
    ["language", "vision", "planners"],
    ["sensing", "tables"],
    ["scenario"],
    ["engine"],
    ["solve", "results"],
    ["distributed"],
    ["study"],
    ["session"],
    ["app"],
]
RANK = {folder: rank for rank, floor in enumerate(ORDER) for folder in floor}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)
SOURCE_SUFFIXES = {".hpp", ".cpp"}


def project_files(root):
    """Every header and source of libhazsim and the CLI, keyed by its path relative to root."""
    files = {}
    for base in ("sim/include", "sim/src", "sim/app"):
        for path in sorted((root / base).rglob("*")):
            if path.suffix in SOURCE_SUFFIXES:
                files[path.relative_to(root).as_posix()] = path.read_text(encoding="utf-8")
    return files


def header_key(include, including):
    """"hazsim/map/graph.hpp" → the header's path relative to the project root; a header named
    relative to the including file (the CLI's own "commands.hpp") is looked up beside it."""
    if include.startswith("hazsim/"):
        return "sim/include/" + include
    return (Path(including).parent / include).as_posix()


def folder_of(relative, folders_by_name):
    parts = Path(relative).parts
    if parts[1] == "app":
        return "app"
    inner = parts[3:] if parts[1] == "include" else parts[2:]  # below sim/include/hazsim or sim/src
    if len(inner) >= 2:
        return inner[0]
    if folders_by_name is not None:
        return folders_by_name.get(Path(relative).stem)
    return None


def measure(root, folders_by_name=None):
    files = project_files(root)
    edges = {name: [header_key(i, name) for i in INCLUDE.findall(text)] for name, text in files.items()}
    floors = {}

    def floor(name, stack=()):
        if name in floors:
            return floors[name]
        if name in stack:
            raise SystemExit(f"include cycle: {' → '.join(stack + (name,))}")
        below = [floor(target, stack + (name,)) for target in edges.get(name, []) if target in files]
        floors[name] = 1 + max(below, default=0)
        return floors[name]

    for name in files:
        floor(name)

    def chain(name):
        targets = [t for t in edges.get(name, []) if t in files]
        if not targets:
            return [name]
        return [name] + chain(max(targets, key=lambda t: floors[t]))

    upward, unplaced = [], []
    for name, targets in sorted(edges.items()):
        source_folder = folder_of(name, folders_by_name)
        if source_folder is None or source_folder not in RANK:
            unplaced.append(name)
            continue
        for target in targets:
            target_folder = folder_of(target, folders_by_name)
            if target_folder is None or target_folder not in RANK:
                continue
            if target_folder != source_folder and RANK[target_folder] >= RANK[source_folder]:
                upward.append((name, source_folder, target, target_folder))
    top = max(floors, key=floors.get)
    return {
        "files": len(files),
        "floors": floors[top],
        "chain": chain(top),
        "upward": upward,
        "unplaced": unplaced,
    }


def folders_from(tree):
    """File stem → folder, as laid out in `tree`."""
    mapping = {}
    for relative in project_files(tree):
        folder = folder_of(relative, None)
        if folder:
            mapping[Path(relative).stem] = folder
    return mapping


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent)
    parser.add_argument("--folders-from", type=Path, help="place files by the folders of this tree")
    parser.add_argument("--check", action="store_true", help="exit 1 on an upward arrow or an unplaced file")
    arguments = parser.parse_args()
    mapping = folders_from(arguments.folders_from) if arguments.folders_from else None
    result = measure(arguments.root, mapping)
    print(f"{result['files']} files; include floors: {result['floors']}")
    print("longest chain: " + " → ".join(Path(n).name for n in result["chain"]))
    print(f"upward arrows: {len(result['upward'])}")
    for name, source_folder, target, target_folder in result["upward"]:
        print(f"  {name} ({source_folder}) includes {target.removeprefix('sim/include/')} ({target_folder})")
    if result["unplaced"]:
        print(f"files in no known folder: {len(result['unplaced'])}")
        for name in result["unplaced"][:20]:
            print(f"  {name}")
    if arguments.check and (result["upward"] or result["unplaced"]):
        sys.exit(1)


if __name__ == "__main__":
    main()
