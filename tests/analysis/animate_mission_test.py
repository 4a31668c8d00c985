"""analysis/animate_mission.py on real missions of the school (iros22 with the surrogate CNN),
whose traces `hazsim run … --json` prints on stdout: one frame per decision and one for the
outcome, each drawing that decision's ŝ, the vertices just observed and the danger drawn; the GIF
has those frames at the size asked for; bad input is one line, exit status 2 and no file. Under an
evolving hazard (iros22-kitchen-fire), each frame shows the building as `hazsim hazard` says it is at
that moment."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_checks import ANALYSIS, analysis_module, map_panel_values, marker_position  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAZSIM = os.environ.get("HAZSIM_CLI", os.path.join(ROOT, "build", "hazsim"))
PYTHON = "/usr/bin/python3"
SCRIPT = os.path.join(ANALYSIS, "animate_mission.py")
PLANNERS = """
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision"]
"""


def run(command, environment=None):
    return subprocess.run(command, capture_output=True, text=True, env=environment)


def checked(command):
    result = run(command)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(command)}: {result.stderr}")
    return result


class AnimateMission(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.path = staticmethod(lambda name: os.path.join(cls.directory.name, name))
        vision = cls.path("vision_cache.h5")
        checked([HAZSIM, "perceive", "vision", "--out", vision])
        with open(os.path.join(ROOT, "scenarios", "iros22.toml"), encoding="utf-8") as handle:
            text = handle.read()
        scenario = cls.path("school.toml")
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(text[:text.index("[[planners]]")] + PLANNERS)
        # The first runs of vision at τ = 2 that end at an exit and in the fire, as the CLI pipes them.
        cls.traces = {}
        for number in range(40):
            result = checked([HAZSIM, "run", scenario, "--planner", "risk-aware", "--modality", "vision", "--tau",
                              "2", "--run", str(number), "--vision-cache", vision, "--json"])
            trace = json.loads(result.stdout)
            cls.traces.setdefault(trace["record"]["end"], trace)
            if "exit" in cls.traces and "hazard" in cls.traces:
                break
        for end, trace in cls.traces.items():
            with open(cls.path(f"{end}.json"), "w", encoding="utf-8") as handle:
                json.dump(trace, handle)
        cls.animate = analysis_module("animate_mission")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def refused(self, trace, out, expected, environment=None):
        result = run([PYTHON, SCRIPT, trace, "--out", out], environment)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)
        self.assertIn(expected, result.stderr)
        self.assertEqual(result.stdout, "")
        self.assertEqual(sorted(os.listdir(os.path.dirname(out))), sorted(self.files_before))

    def setUp(self):
        self.files_before = os.listdir(self.directory.name)

    def test_both_ends_were_found(self):
        self.assertEqual(sorted(self.traces), ["exit", "hazard"])

    def test_the_gif_has_one_frame_per_decision_and_one_for_the_outcome(self):
        for end, trace in self.traces.items():
            out = self.path(f"{end}.gif")
            result = run([PYTHON, SCRIPT, self.path(f"{end}.json"), "--out", out, "--fps", "4", "--dpi", "40"])
            self.assertEqual(result.returncode, 0, result.stderr)
            with Image.open(out) as gif:
                self.assertEqual(gif.format, "GIF")
                self.assertEqual(gif.n_frames, len(trace["decisions"]) + 1, end)
                width, height = self.animate.FIGURE_SIZE
                self.assertEqual(gif.size, (round(width * 40), round(height * 40)))
                self.assertEqual(gif.info["duration"], 250)  # 4 frames per second
            self.assertFalse(any(".tmp" in name for name in os.listdir(self.directory.name)))

    def test_an_mp4_has_the_same_frames_where_ffmpeg_is_present(self):
        if shutil.which("ffmpeg") is None or shutil.which("ffprobe") is None:
            self.skipTest("ffmpeg is not installed (it is optional: hazsim's set-up does not install it)")
        for end, trace in self.traces.items():
            out = self.path(f"{end}.mp4")
            result = run([PYTHON, SCRIPT, self.path(f"{end}.json"), "--out", out, "--dpi", "40"])
            self.assertEqual(result.returncode, 0, result.stderr)
            probe = checked(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                             "stream=nb_read_frames", "-of", "csv=p=0", out])
            self.assertEqual(int(probe.stdout.strip()), len(trace["decisions"]) + 1, end)

    def test_each_frame_draws_its_decision(self):
        for end, trace in self.traces.items():
            data = self.animate.animation_data(trace)
            frames = data["frames"]
            self.assertEqual(len(frames), len(trace["decisions"]) + 1)
            positions = {(float(v["x"]), float(v["y"])): i for i, v in enumerate(trace["vertices"])}
            where = {v["id"]: (float(v["x"]), float(v["y"])) for v in trace["vertices"]}
            figure, axis = self.animate.animation_figure(data)
            for decision, frame in zip(trace["decisions"], frames):
                self.animate.draw_frame(axis, data, frame)
                values, unobserved = map_panel_values(axis, positions)
                self.assertEqual(values, dict(enumerate(decision["survival"])))
                self.assertEqual(unobserved, {i for i, o in enumerate(decision["observed"]) if not o})
                self.assertEqual(marker_position(axis, "current"), where[decision["vertex"]])
                outlined = [tuple(map(float, p)) for c in axis.collections if c.get_gid() == "just-observed"
                            for p in c.get_offsets()]
                self.assertEqual(outlined, [where[o["vertex"]] for o in decision["observations"]])
                title = axis.get_title()
                self.assertIn(f"step {decision['step']}, t = {decision['time']:.1f} s", title)
                if decision["danger"] is None:
                    self.assertIn("no danger drawn yet", title)
                else:
                    self.assertIn(f"D = {decision['danger']['level']} ≤ τ = 2", title)
            last = frames[-1]
            self.animate.draw_frame(axis, data, last)
            final = trace["record"]["final_vertex"]
            self.assertEqual(marker_position(axis, "current"), where[final])
            self.assertEqual(last["path"], trace["path"])
            if end == "hazard":
                self.assertIn(f"killed at {final}", axis.get_title())
                self.assertIn(f"D = {trace['last_entry']['danger']['level']} > τ = 2", axis.get_title())
                self.assertEqual(marker_position(axis, "killed"), where[final])
            else:
                self.assertIn(f"escaped at {final}", axis.get_title())
                self.assertIsNone(marker_position(axis, "killed"))

    def test_bad_input_is_one_line_and_no_file(self):
        exit_trace = self.path("exit.json")
        self.refused(exit_trace, self.path("x.png"), "unknown suffix '.png' (write .gif or .mp4)")
        self.refused(exit_trace, self.path("x.mp4"), "an MP4 needs ffmpeg, which is missing from PATH",
                     dict(os.environ, PATH=self.directory.name))
        self.refused(self.path("none.json"), self.path("x.gif"), "none.json")
        with open(self.path("list.json"), "w", encoding="utf-8") as handle:
            json.dump([1, 2], handle)
        self.files_before = os.listdir(self.directory.name)
        self.refused(self.path("list.json"), self.path("x.gif"), "not a hazsim run trace")
        older = dict(self.traces["exit"])
        older["decisions"] = [{k: v for k, v in d.items() if k != "beliefs"} for d in older["decisions"]]
        with open(self.path("older.json"), "w", encoding="utf-8") as handle:
            json.dump(older, handle)
        del older["last_entry"]
        with open(self.path("oldest.json"), "w", encoding="utf-8") as handle:
            json.dump(older, handle)
        self.files_before = os.listdir(self.directory.name)
        self.refused(self.path("older.json"), self.path("x.gif"), "decisions[0] has no 'beliefs' (written by an older")
        self.refused(self.path("oldest.json"), self.path("x.gif"), "the trace has no 'last_entry'")


class AnimateEvolvingHazard(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        scenario = os.path.join(cls.directory.name, "fire.toml")
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(f'extends = "{os.path.join(ROOT, "scenarios", "iros22-kitchen-fire.toml")}"\n'
                         '[[planners]]\nname = "shortest-path"\nmodalities = ["no-sensor"]\n')
        environment = dict(os.environ, HAZSIM_RESULTS=cls.directory.name)
        cls.runs = []
        for number in (0, 1):
            mission = run([HAZSIM, "run", scenario, "--planner", "shortest-path", "--modality", "no-sensor", "--tau", "4",
                           "--run", str(number), "--json"], environment)
            hazard = run([HAZSIM, "hazard", scenario, "--run", str(number), "--json"], environment)
            if mission.returncode or hazard.returncode:
                raise AssertionError(mission.stderr + hazard.stderr)
            cls.runs.append((json.loads(mission.stdout), json.loads(hazard.stdout)))
        cls.animate = analysis_module("animate_mission")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def test_each_frame_shows_the_hazard_of_its_moment(self):
        for trace, hazard in self.runs:
            changes = {vertex["id"]: vertex["changes"] for vertex in hazard["vertices"]}
            data = self.animate.animation_data(trace)
            figure, axis = self.animate.animation_figure(data, hazard=True)
            times = [d["time"] for d in trace["decisions"]] + [trace["record"]["time"]]
            for time, frame in zip(times, data["frames"]):
                expected = [[level for at, level in changes[v] if at <= time][-1] for v in data["ids"]]
                self.assertEqual(frame["hazard"], expected)
                self.animate.draw_frame(axis, data, frame)
                for level in (2, 3, 4, 5):
                    halos = sorted(tuple(map(float, p)) for c in axis.collections if c.get_gid() == f"hazard-{level}"
                                   for p in c.get_offsets())
                    at_level = sorted((float(x), float(y)) for x, y, now in zip(data["x"], data["y"], expected)
                                      if now == level)
                    self.assertEqual(halos, at_level, (time, level))
                self.assertIn(f"hazard: {expected.count(5)} vertices at level 5 now", axis.get_title())


class AnimateClosures(unittest.TestCase):
    """A kitchen fire whose exit 54 closes at 20 s and whose link 40–53 closes at 10 s: each frame
    marks what has closed by its time, and nothing else."""

    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        scenario = os.path.join(cls.directory.name, "closing.toml")
        with open(scenario, "w", encoding="utf-8") as handle:
            handle.write(f'extends = "{os.path.join(ROOT, "scenarios", "iros22-kitchen-fire.toml")}"\n'
                         '[[planners]]\nname = "shortest-path"\nmodalities = ["no-sensor"]\n'
                         '[[hazard.closures]]\nexit = 54\nat = 20\n[[hazard.closures]]\nlink = [40, 53]\nat = 10\n')
        mission = run([HAZSIM, "run", scenario, "--planner", "shortest-path", "--modality", "no-sensor", "--tau", "4",
                       "--run", "0", "--json"], dict(os.environ, HAZSIM_RESULTS=cls.directory.name))
        if mission.returncode:
            raise AssertionError(mission.stderr)
        cls.trace = json.loads(mission.stdout)
        cls.animate = analysis_module("animate_mission")

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def test_each_frame_marks_what_has_closed_by_its_time(self):
        data = self.animate.animation_data(self.trace)
        figure, axis = self.animate.animation_figure(data, hazard=True, closures=True)
        where = dict(zip(data["ids"], zip(data["x"], data["y"])))
        times = [d["time"] for d in self.trace["decisions"]] + [self.trace["record"]["time"]]
        self.assertGreater(times[-1], 20, "the mission outlasts both closures")
        for time, frame in zip(times, data["frames"]):
            vertices = ["54"] if time >= 20 else []
            links = [("40", "53")] if time >= 10 else []
            self.assertEqual(frame["closed"], (vertices, links), time)
            self.animate.draw_frame(axis, data, frame)
            squares = [tuple(map(float, p)) for c in axis.collections if c.get_gid() == "closed-vertex"
                       for p in c.get_offsets()]
            self.assertEqual(squares, [tuple(map(float, where[v])) for v in vertices])
            self.assertEqual(len([line for line in axis.lines if line.get_gid() == "closed-link"]), len(links))


if __name__ == "__main__":
    unittest.main()
