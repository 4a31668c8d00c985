#!/usr/bin/env python3
"""The sizes a reader meets in libhazsim and the CLI: lines per source file and per function.

    tools/code_size.py [--root TREE] [--top N]

Prints the longest files, the longest functions (from the line of their name to their closing
brace, as written, comments included) and the median file. Functions are found by a small brace
scanner over the code with comments and string literals blanked out: a `{` whose preceding text has
a parameter list and is not a control statement, a class, a namespace or an initialiser opens a
function; everything up to the matching `}` (lambdas and local classes included) belongs to it. It
is a measurement for notes and reviews, not a parser.
"""
import argparse
import re
import statistics
from pathlib import Path

SOURCES = ("sim/src", "sim/app", "sim/include")
NOT_FUNCTIONS = re.compile(r"^\s*(namespace|class|struct|enum|union|if|for|while|switch|catch|do|else|try|extern)\b")


def blank_comments_and_strings(text):
    """The text with comments and string/character literals replaced by spaces (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text[i] in "\"'":
            quote, j = text[i], i + 1
            if text[i] == '"' and i > 0 and text[i - 1] == "R":  # raw string R"(…)"
                end = text.find(')"', i)
                j = n if end < 0 else end + 2
            else:
                while j < n and text[j] != quote:
                    j += 2 if text[j] == "\\" else 1
                j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


def functions(path):
    """(name, first line, lines) of every function defined in the file."""
    code = blank_comments_and_strings(path.read_text(encoding="utf-8"))
    found, depth, start, header_begin = [], 0, None, 0
    for i, c in enumerate(code):
        if c in ";}" and start is None:
            header_begin = i + 1
        if c == "{":
            header = code[header_begin:i]
            if start is None and "(" in header and ")" in header and not NOT_FUNCTIONS.match(header.strip() or "x") \
                    and not header.rstrip().endswith("=") and "=" not in header.split("(")[0]:
                name = re.findall(r"([~\w:]+)\s*\(", header)
                start = (name[0] if name else "?", code.count("\n", 0, header_begin + len(header) - len(header.lstrip())) + 1,
                         depth)
            depth += 1
            if start is None:
                header_begin = i + 1
        elif c == "}":
            depth -= 1
            if start is not None and depth == start[2]:
                last = code.count("\n", 0, i) + 1
                found.append((start[0], start[1], last - start[1] + 1))
                start = None
                header_begin = i + 1
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent)
    parser.add_argument("--top", type=int, default=5)
    arguments = parser.parse_args()
    files = [p for base in SOURCES for p in sorted((arguments.root / base).rglob("*")) if p.suffix in (".cpp", ".hpp")]
    sizes = sorted(((len(p.read_text(encoding="utf-8").splitlines()), p) for p in files), reverse=True)
    print(f"{len(files)} files; median {statistics.median(s for s, _ in sizes):.0f} lines")
    print("longest files:")
    for lines, path in sizes[: arguments.top]:
        print(f"  {lines:5d}  {path.relative_to(arguments.root)}")
    every = [(lines, name, path, line) for path in files if path.suffix == ".cpp"
             for name, line, lines in functions(path)]
    every.sort(reverse=True)
    print(f"longest functions (of {len(every)}):")
    for lines, name, path, line in every[: arguments.top]:
        print(f"  {lines:5d}  {name}  ({path.relative_to(arguments.root)}:{line})")


if __name__ == "__main__":
    main()
