"""The architecture rule of docs/architecture.md: no file includes a header from a folder above its own."""
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CHECKER = ROOT / "tools" / "include_layers.py"


def write(root, relative, text):
    path = root / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def check(root):
    return subprocess.run([sys.executable, str(CHECKER), "--root", str(root), "--check"], capture_output=True,
                          text=True)


class IncludeLayers(unittest.TestCase):
    def test_the_project_has_no_upward_include(self):
        result = check(ROOT)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("upward arrows: 0", result.stdout)

    def test_an_upward_include_is_refused(self):
        with tempfile.TemporaryDirectory() as directory:
            root = Path(directory)
            write(root, "sim/include/hazsim/core/rng.hpp", "#pragma once\n")
            write(root, "sim/include/hazsim/engine/sweep.hpp", '#pragma once\n#include "hazsim/core/rng.hpp"\n')
            write(root, "sim/src/core/rng.cpp", '#include "hazsim/core/rng.hpp"\n#include "hazsim/engine/sweep.hpp"\n')
            result = check(root)
            self.assertEqual(result.returncode, 1, result.stdout)
            self.assertIn("sim/src/core/rng.cpp (core) includes hazsim/engine/sweep.hpp (engine)", result.stdout)
            self.assertIn("include floors: 3", result.stdout)

    def test_siblings_may_not_include_each_other(self):
        with tempfile.TemporaryDirectory() as directory:
            root = Path(directory)
            write(root, "sim/include/hazsim/language/cache.hpp", "#pragma once\n")
            write(root, "sim/include/hazsim/vision/cache.hpp", '#pragma once\n#include "hazsim/language/cache.hpp"\n')
            result = check(root)
            self.assertEqual(result.returncode, 1, result.stdout)
            self.assertIn("(vision) includes hazsim/language/cache.hpp (language)", result.stdout)

    def test_a_file_outside_the_known_folders_is_refused(self):
        with tempfile.TemporaryDirectory() as directory:
            root = Path(directory)
            write(root, "sim/include/hazsim/misc/thing.hpp", "#pragma once\n")
            result = check(root)
            self.assertEqual(result.returncode, 1, result.stdout)
            self.assertIn("files in no known folder: 1", result.stdout)


if __name__ == "__main__":
    unittest.main()
