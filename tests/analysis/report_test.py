"""`hazsim report DIR` in a real browser: for a sweep, a study and a leaderboard, headless Chromium
(Debian's chromium-headless-shell) opens report.html from disk, logs nothing on its console, and
shows every figure: each image of the DOM has decoded, and the screenshot, where the DOM places
each image, shows that image's own pixels. Negative controls show that a broken image and a
script error are caught."""

import base64
import io
import os
import re
import shutil
import subprocess
import tempfile
import textwrap
import unittest

import numpy as np
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
CHROMIUM = shutil.which("chromium-headless-shell") or "/usr/bin/chromium-headless-shell"
WINDOW = (1200, 5000)


def hazsim(*arguments):
    done = subprocess.run([HAZSIM, *arguments], capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError(f"hazsim {' '.join(arguments)} failed:\n{done.stderr}")
    return done.stdout


def browse(page, *flags):
    """(stdout, stderr) of headless Chromium on the page opened from disk, after its scripts ran."""
    # --disable-dev-shm-usage: a container's small /dev/shm would otherwise crash the renderer.
    done = subprocess.run([CHROMIUM, "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--hide-scrollbars",
                           "--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
                           f"--window-size={WINDOW[0]},{WINDOW[1]}", *flags, "file://" + os.path.abspath(page)], capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        raise AssertionError(f"chromium failed on {page}:\n{done.stderr[-2000:]}")
    return done.stdout, done.stderr


def console_lines(stderr):
    return [line for line in stderr.splitlines() if "CONSOLE" in line]


def images_of(dom):
    """(loaded, (left, top, width, height), decoded image) per <img> of the dumped DOM."""
    found = []
    for tag in re.findall(r"<img [^>]*>", dom):
        source = re.search(r'src="data:image/\w+;base64,([^"]+)"', tag)
        loaded = re.search(r'data-loaded="(\w+)"', tag)
        box = re.search(r'data-box="([\d,.-]+)"', tag)
        decoded = Image.open(io.BytesIO(base64.b64decode(source.group(1)))).convert("RGB") if source else None
        found.append((loaded.group(1) if loaded else None,
                      tuple(int(v) for v in box.group(1).split(",")) if box else None, decoded))
    return found


class ReportInABrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.path.exists(CHROMIUM):
            raise AssertionError("chromium-headless-shell is missing (the set-up installs it: tools/setup.sh)")
        cls.directory = tempfile.TemporaryDirectory()
        scenario = cls.write("sweep.toml", f'''\
            extends = "{os.path.join(ROOT, "scenarios", "iros22.toml")}"
            runs = 30
            [[planners]]
            name = "shortest-path"
            modalities = ["no-sensor"]
            [[planners]]
            name = "risk-aware"
            modalities = ["no-sensor", "oracle"]
            ''')
        cls.sweep = cls.path("sweep")
        hazsim("sweep", scenario, "--out", cls.sweep, "--quiet")
        base = cls.write("study-base.toml", f'''\
            extends = "{os.path.join(ROOT, "scenarios", "school-rooms.toml")}"
            runs = 10
            [[planners]]
            name = "shortest-path"
            modalities = ["no-sensor"]
            [[planners]]
            name = "risk-aware"
            modalities = ["no-sensor", "oracle"]
            ''')
        family = cls.write("family.toml", f'''\
            name = "report-family"
            base = "{base}"
            count = 2
            [generator]
            kind = "random-blobs"
            seed = 5
            ''')
        cls.study = cls.path("study")
        hazsim("study", family, "--out", cls.study, "--quiet")
        leaderboard = cls.write("leaderboard.toml", f'''\
            name = "report-leaderboard"
            runs = 20
            taus = [2, 3]
            modalities = ["no-sensor", "oracle"]
            baseline = "shortest-path"
            timing_runs = 5
            [[sets]]
            name = "iros22"
            scenario = "{os.path.join(ROOT, "scenarios", "iros22.toml")}"
            [[planners]]
            name = "shortest-path"
            modalities = ["no-sensor"]
            [[planners]]
            name = "risk-aware"
            ''')
        cls.leaderboard = cls.path("leaderboard")
        hazsim("study", leaderboard, "--out", cls.leaderboard, "--quiet")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def path(cls, name):
        return os.path.join(cls.directory.name, name)

    @classmethod
    def write(cls, name, text):
        with open(cls.path(name), "w", encoding="utf-8") as handle:
            handle.write(textwrap.dedent(text))
        return cls.path(name)

    def report(self, directory):
        out = hazsim("report", directory).strip().splitlines()[-1]
        self.assertEqual(out, os.path.join(directory, "report.html"))
        with open(out, encoding="utf-8") as handle:
            text = handle.read()
        self.assertNotRegex(text, r'(src|href)="(https?:)?//')  # self-contained: nothing fetched
        return out, text

    def check_in_browser(self, page, images, sections):
        dom, stderr = browse(page, "--dump-dom")
        self.assertEqual(console_lines(stderr), [])
        self.assertIn(f'data-images-loaded="{images}/{images}"', dom)
        for heading in sections:
            self.assertTrue(f"<h2>{heading}</h2>" in dom, f"no section '{heading}'")
        self.assertGreaterEqual(dom.count("<table>"), 2)  # the results' tables and the provenance
        shot = self.path(os.path.basename(os.path.dirname(page)) + ".png")
        browse(page, f"--screenshot={shot}")
        screen = np.asarray(Image.open(shot).convert("RGB"), dtype=float)
        self.assertEqual(screen.shape[:2], (WINDOW[1], WINDOW[0]))
        for loaded, (left, top, width, height), decoded in images_of(dom):
            self.assertEqual(loaded, "yes")
            self.assertLessEqual(top + height, WINDOW[1], "an image below the screenshot")
            # The border is 1 px: the image's own pixels lie inside it.
            painted = screen[top + 1: top + height - 1, left + 1: left + width - 1]
            expected = np.asarray(decoded.resize((painted.shape[1], painted.shape[0])), dtype=float)
            self.assertLess(np.abs(painted - expected).mean(), 12.0, "the screenshot does not show the DOM's image")
            self.assertGreater(painted.std(), 10.0)  # a figure, not a blank

    def test_a_sweeps_report(self):
        page, text = self.report(self.sweep)
        self.assertIn("Replayed by hazsim run: the same record as the sweep", text)
        self.check_in_browser(page, 2, ["Success rate per τ", "One mission", "The paper's claims", "Tables",
                                        "Provenance"])

    def test_a_studys_report(self):
        page, text = self.report(self.study)
        self.assertIn("Replayed by hazsim run", text)
        self.check_in_browser(page, 2, ["Gains across the scenarios", "One mission", "Tables"])

    def test_a_leaderboards_report(self):
        page, _ = self.report(self.leaderboard)
        self.check_in_browser(page, 2, ["Gain against decision time", "One mission", "Tables"])

    def test_the_browser_checks_catch_a_broken_page(self):
        page, text = self.report(self.sweep)
        broken = self.path("broken.html")
        with open(broken, "w", encoding="utf-8") as handle:
            handle.write(text.replace("base64,", "base64,AAAA", 1).replace("</body>", "<script>missing();</script></body>"))
        dom, stderr = browse(broken, "--dump-dom")
        self.assertNotEqual(console_lines(stderr), [])
        self.assertIn('data-images-loaded="1/2"', dom)

    def test_run_replays_the_recorded_scenario_of_a_results_file(self):
        """`hazsim run RESULTS` replays the scenario the results recorded, not what its file says now."""
        import h5py

        with h5py.File(os.path.join(self.sweep, "results.h5"), "r") as handle:
            cells = [(p.decode(), m.decode(), int(t)) for p, m, t in
                     zip(handle["cells/planner"][:], handle["cells/modality"][:], handle["cells/tau"][:])]
            cell = cells.index(("risk-aware", "oracle", 3))
            steps = [int(handle["runs/steps"][run, cell]) for run in range(30)]
        scenario = self.path("sweep.toml")
        with open(scenario, encoding="utf-8") as handle:
            text = handle.read()
        try:
            with open(scenario, "w", encoding="utf-8") as handle:  # the file now says another seed
                handle.write(text.replace("runs = 30", "runs = 30\nseed = 99"))
            replayed, from_file = [], []
            for run in range(30):
                for source, into in ((self.sweep, replayed), (scenario, from_file)):
                    line = hazsim("run", source, "--planner", "risk-aware", "--modality", "oracle", "--tau", "3",
                                  "--run", str(run))
                    into.append(int(re.search(r"after (\d+) steps", line).group(1)))
        finally:
            with open(scenario, "w", encoding="utf-8") as handle:
                handle.write(text)
        self.assertEqual(replayed, steps)
        self.assertNotEqual(from_file, steps)  # the file alone would have replayed another world

    def test_bad_directories_are_one_line(self):
        for directory, message in ((self.path("nowhere"), "no such directory"),
                                   (self.directory.name, "neither a sweep")):
            done = subprocess.run([HAZSIM, "report", directory], capture_output=True, text=True)
            self.assertEqual(done.returncode, 2)
            self.assertEqual(len(done.stderr.strip().splitlines()), 1)
            self.assertIn(message, done.stderr)


if __name__ == "__main__":
    unittest.main()
