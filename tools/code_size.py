#!/usr/bin/env python3
"""The size of libhazsim's and the CLI's code: the longest functions (by Universal Ctags, which
knows where a C++ function ends) and the longest files, against the limits docs/architecture.md
sets — a function of at most 80 lines, a file of at most 500.

    tools/code_size.py             # the longest functions and files
    tools/code_size.py --check     # the same, exit status 1 when one is over its limit
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FUNCTION_LIMIT = 80
FILE_LIMIT = 500


def functions(root):
    """(lines, path, first line, name) of every named function in sim/."""
    result = subprocess.run(["ctags", "--output-format=json", "--fields=+ne", "--kinds-C++=f", "--languages=C++",
                             "-R", "-f", "-", "sim"], cwd=root, capture_output=True, text=True, check=True)
    rows = []
    for line in result.stdout.splitlines():
        tag = json.loads(line)
        if tag.get("kind") == "function" and "end" in tag and not tag["name"].startswith("__anon"):
            rows.append((tag["end"] - tag["line"] + 1, tag["path"], tag["line"], tag["name"]))
    return sorted(rows, reverse=True)


def files(root):
    """(lines, path) of every source and header in sim/."""
    rows = []
    for path in sorted((root / "sim").rglob("*")):
        if path.suffix in (".cpp", ".hpp"):
            rows.append((len(path.read_text(encoding="utf-8").splitlines()), path.relative_to(root).as_posix()))
    return sorted(rows, reverse=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit status 1 when a function or a file is too long")
    parser.add_argument("--root", type=Path, default=ROOT)
    parser.add_argument("--most", type=int, default=5, help="how many of each to list")
    arguments = parser.parse_args()
    longest_functions = functions(arguments.root)
    longest_files = files(arguments.root)
    print(f"{len(longest_functions)} functions; longest:")
    for lines, path, first, name in longest_functions[:arguments.most]:
        print(f"  {lines:4} lines  {path}:{first} {name}")
    print(f"{len(longest_files)} files; longest:")
    for lines, path in longest_files[:arguments.most]:
        print(f"  {lines:4} lines  {path}")
    over = [f"{path}:{first} {name} ({lines} lines)" for lines, path, first, name in longest_functions
            if lines > FUNCTION_LIMIT]
    over += [f"{path} ({lines} lines)" for lines, path in longest_files if lines > FILE_LIMIT]
    print(f"over the limits ({FUNCTION_LIMIT} lines a function, {FILE_LIMIT} a file): {len(over)}")
    for item in over:
        print(f"  {item}")
    return 1 if arguments.check and over else 0


if __name__ == "__main__":
    sys.exit(main())
