"""docs/architecture.md's limits on the code: no function in sim/ over 80 lines, no file over 500
(tools/code_size.py, which measures functions with Universal Ctags)."""
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "code_size.py"


def check(root):
    return subprocess.run([sys.executable, str(TOOL), "--root", str(root), "--check"], capture_output=True, text=True)


class CodeSize(unittest.TestCase):
    def test_the_project_keeps_its_limits(self):
        result = check(ROOT)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("over the limits (80 lines a function, 500 a file): 0", result.stdout)

    def test_a_long_function_and_a_long_file_are_refused(self):
        with tempfile.TemporaryDirectory() as directory:
            root = Path(directory)
            (root / "sim" / "src").mkdir(parents=True)
            body = "".join(f"  x += {i};\n" for i in range(90))
            (root / "sim" / "src" / "long.cpp").write_text(f"int long_one(int x) {{\n{body}  return x;\n}}\n")
            (root / "sim" / "src" / "big.hpp").write_text("// a line\n" * 501)
            result = check(root)
            self.assertEqual(result.returncode, 1, result.stdout)
            self.assertIn("sim/src/long.cpp:1 long_one (93 lines)", result.stdout)
            self.assertIn("sim/src/big.hpp (501 lines)", result.stdout)


if __name__ == "__main__":
    unittest.main()
