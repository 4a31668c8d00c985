"""One self-contained HTML page for a sweep, a study or a leaderboard (`hazsim report DIR`): its
tables, its figures, the paper's claims checked on it, one animated mission and the provenance.
Every image is inside the page (PNG and GIF as data URIs) and nothing is fetched, so the page
works opened from disk, mailed or archived. The figures are drawn by the analysis scripts
themselves, so the page shows what they show; the mission is replayed by `hazsim run RESULTS.h5` (the scenario
the results recorded) and checked against the sweep's own record of that run.

The mission shown: the cell of the highest success rate among the cells compared with a baseline
whose team senses (not oracle or full-knowledge, told the dangers), else among the compared cells,
else among all, ties to the first; its first successful run, else run 0. For a study or a
leaderboard, in its first member sweep.

    /usr/bin/python3 analysis/report.py DIR [--out FILE] [--hazsim PATH] [--python FILE ...] [--plugin LIB ...]
"""

import argparse
import base64
import html
import json
import os
import subprocess
import sys
import tempfile

import markdown
import numpy as np

from hazsim_files import LayoutError, REPOSITORY, description, open_layout, results_directory, run, text_attribute

ANALYSIS = os.path.dirname(os.path.abspath(__file__))
# The provenance shown, in this order: results.h5's root attributes (docs/data-formats.md).
PROVENANCE = ["scenario_name", "scenario_file", "scenario_sha256", "hazsim_version", "provenance_git_revision",
              "provenance_inputs_key", "seed", "runs", "records", "dataset_file", "provenance_dataset_sha256",
              "language_cache", "language_model", "vision_cache", "vision_source", "vision_detail", "tempering_file"]
STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; } th { background: #f2f2f2; }
figure { margin: 1em 0; } img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; } .warning { background: #fff3cd; padding: 0.6em; }
code { background: #f5f5f5; padding: 0 0.2em; }
"""
# Marks every image once the page has loaded (decoded, with its size and place), so a browser test
# can compare the screenshot with the DOM.
CHECK_SCRIPT = """
window.addEventListener("load", function () {
  var images = document.querySelectorAll("img"), loaded = 0;
  images.forEach(function (image) {
    var box = image.getBoundingClientRect(), ok = image.complete && image.naturalWidth > 0;
    image.dataset.loaded = ok ? "yes" : "no";
    image.dataset.box = [box.left + window.scrollX, box.top + window.scrollY, box.width, box.height]
      .map(Math.round).join(",");
    if (ok) { loaded += 1; }
  });
  document.body.dataset.imagesLoaded = loaded + "/" + images.length;
});
"""


class Report:
    """The page's sections, in order, as HTML."""

    def __init__(self, title):
        self.title = title
        self.sections = []

    def add(self, heading, body):
        self.sections.append(f"<section><h2>{html.escape(heading)}</h2>\n{body}\n</section>")

    def page(self):
        return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                f"<title>{html.escape(self.title)}</title><style>{STYLE}</style>"
                f"<script>{CHECK_SCRIPT}</script></head>\n<body>\n<h1>{html.escape(self.title)}</h1>\n"
                + "\n".join(self.sections) + "\n</body></html>\n")


def figure(data, mime, alt, caption):
    encoded = base64.b64encode(data).decode("ascii")
    return (f'<figure><img src="data:{mime};base64,{encoded}" alt="{html.escape(alt)}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def markdown_file(path):
    with open(path, encoding="utf-8") as handle:
        return markdown.markdown(handle.read(), extensions=["tables"])


def note(text):
    return f'<p class="warning">{html.escape(text)}</p>'


def command_output(command, what):
    """The command's stdout; a LayoutError with its last stderr line when it fails."""
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no message"])[-1]
        raise LayoutError(f"{what} failed: {last}")
    return done.stdout


def drawn(script, arguments, suffix, workspace):
    """The bytes of the figure `script` draws into a file of `workspace`."""
    out = os.path.join(workspace, os.path.basename(script) + suffix)
    command_output([sys.executable, os.path.join(ANALYSIS, script), *arguments, "--out", out], script)
    with open(out, "rb") as handle:
        return handle.read()


def kind_of(directory):
    if os.path.isfile(os.path.join(directory, "leaderboard.csv")):
        return "leaderboard"
    if os.path.isfile(os.path.join(directory, "study.csv")):
        return "study"
    if os.path.isfile(os.path.join(directory, "results.h5")):
        return "sweep"
    raise LayoutError(f"{directory}: neither a sweep (results.h5), a study (study.csv) nor a leaderboard "
                      "(leaderboard.csv)")


def member_results(directory):
    """The first results.h5 below a study's or a leaderboard's directory, in sorted order."""
    for root, subdirectories, names in sorted(os.walk(directory)):
        subdirectories.sort()
        if "results.h5" in names:
            return os.path.join(root, "results.h5")
    return None


def resolved_path(portable):
    """A path as results record it (core/paths.hpp's portable form) on this machine; None when it
    names a place this script cannot resolve."""
    for prefix, base in (("<results>/", results_directory()), ("<hazsim>/", REPOSITORY)):
        if portable.startswith(prefix):
            return os.path.join(base, portable[len(prefix):])
    if os.path.isabs(portable):
        return portable
    # Relative as the sweep was given it: from where it ran, most often hazsim's own directory.
    for base in (os.getcwd(), REPOSITORY):
        if os.path.exists(os.path.join(base, portable)):
            return os.path.join(base, portable)
    return None


def provenance_table(handle):
    rows = "".join(f"<tr><th>{html.escape(name)}</th><td><code>{html.escape(text_attribute(handle, name))}</code>"
                   "</td></tr>" for name in PROVENANCE if name in handle.attrs)
    return f"<table>{rows}</table>"


def shown_mission(handle):
    """(cell, run) of the mission shown (the module docstring's rule)."""
    rates = handle["cells/rate"][:]
    compared = handle["cells/baseline"][:] >= 0
    told = np.isin([m.decode() for m in handle["cells/modality"][:]], ["oracle", "full-knowledge"])
    candidates = next(c for c in (np.flatnonzero(compared & ~told), np.flatnonzero(compared), np.arange(len(rates)))
                      if c.size)
    cell = int(candidates[np.argmax(rates[candidates])])
    run_index = 0
    if "runs/success" in handle and handle["runs/success"].shape[0] > 0:
        successes = np.flatnonzero(handle["runs/success"][:, cell])
        run_index = int(successes[0]) if successes.size else 0
    return cell, run_index


def mission_section(results, hazsim, loaders, workspace):
    """The animated mission (or why there is none), with the check against the sweep's record."""
    with open_layout(results, "hazsim-results", 2) as handle:
        cell, run_index = shown_mission(handle)
        planner = handle["cells/planner"][cell].decode()
        modality = handle["cells/modality"][cell].decode()
        tau = int(handle["cells/tau"][cell])
        caches = [(option, resolved_path(text_attribute(handle, attribute)))
                  for option, attribute in (("--vision-cache", "vision_cache"), ("--language-cache", "language_cache"),
                                            ("--tempering", "tempering_file"))
                  if text_attribute(handle, attribute)]
        recorded = None
        if "runs/steps" in handle and handle["runs/steps"].shape[0] > run_index:
            recorded = (int(handle["runs/steps"][run_index, cell]), bool(handle["runs/success"][run_index, cell]))
    what = f"{planner} / {modality} / τ = {tau}, run {run_index}"
    trace = os.path.join(workspace, "mission.json")
    # The results stand for the scenario they recorded: the very scenario swept, overrides included.
    command = [hazsim, "run", results, "--planner", planner, "--modality", modality, "--tau", str(tau), "--run",
               str(run_index), "--json", trace, *loaders]
    for option, path in caches:
        if path is not None:
            command += [option, path]
    try:
        command_output(command, "hazsim run")
        gif = drawn("animate_mission.py", [trace], ".gif", workspace)
    except LayoutError as error:
        return note(f"No mission shown ({what}): {error}")
    with open(trace, encoding="utf-8") as handle:
        replayed = json.load(handle)["record"]
    check = ""
    if recorded is not None:
        same = (replayed["steps"], replayed["success"]) == recorded
        check = (" Replayed by hazsim run: the same record as the sweep's run." if same else
                 f" Replayed by hazsim run, the record DIFFERS from the sweep's ({recorded[0]} steps, success "
                 f"{recorded[1]}): the inputs changed since the sweep.")
    caption = (f"{what}: {replayed['end']} after {replayed['steps']} steps, a frame per decision "
               f"(the map coloured by the team's ŝ).{check}")
    return figure(gif, "image/gif", f"mission {what}", caption)


def claims_section(name, directory, hazsim, workspace):
    table = os.path.join(workspace, "claims.md")
    try:
        command_output([hazsim, "claims", f"{name}={directory}", "--out", table], "hazsim claims")
    except LayoutError as error:
        return note(f"The paper's claims could not be checked here: {error}")
    return markdown_file(table)


def build_report(directory, hazsim, loaders):
    kind = kind_of(directory)
    name = os.path.basename(os.path.abspath(directory))
    results = os.path.join(directory, "results.h5") if kind == "sweep" else member_results(directory)
    surrogate = False
    if results:
        with open_layout(results, "hazsim-results", 2) as handle:
            surrogate = text_attribute(handle, "vision_source") == "surrogate"
    report = Report(f"hazsim report: {kind} {name}")
    with tempfile.TemporaryDirectory(prefix="hazsim-report-") as workspace:
        if surrogate:
            report.add("Vision", note("Vision estimates come from the calibrated SURROGATE of the CNN, not from a "
                                      "real network."))
        surrogate_flag = ["--surrogate"] if surrogate else []
        if kind == "sweep":
            tables = markdown_file(os.path.join(directory, "summary.md"))
            png = drawn("plot_success_rate.py", [results], ".png", workspace)
            report.add("Success rate per τ", figure(png, "image/png", "success rate per tau",
                                                    "Success rate and paired gain per τ (plot_success_rate.py)."))
        elif kind == "study":
            tables = markdown_file(os.path.join(directory, "study.md"))
            png = drawn("plot_study.py", [directory, "--planner", "all", *surrogate_flag], ".png", workspace)
            report.add("Gains across the scenarios", figure(png, "image/png", "study gains",
                                                            "Every planner's gains per modality (plot_study.py)."))
        else:
            tables = markdown_file(os.path.join(directory, "leaderboard.md"))
            png = drawn("plot_leaderboard.py", [directory, *surrogate_flag], ".png", workspace)
            report.add("Gain against decision time", figure(png, "image/png", "leaderboard",
                                                            "Each planner's gain against its time per decision "
                                                            "(plot_leaderboard.py)."))
        if results:
            report.add("One mission", mission_section(results, hazsim, loaders, workspace))
        if kind != "leaderboard":
            report.add("The paper's claims", claims_section(name, directory, hazsim, workspace))
        report.add("Tables", tables)
        if results:
            with open_layout(results, "hazsim-results", 2) as handle:
                heading = "Provenance" if kind == "sweep" else f"Provenance (of {os.path.relpath(results, directory)})"
                report.add(heading, provenance_table(handle))
    return report.page()


def main():
    parser = argparse.ArgumentParser(description=description(__doc__))
    parser.add_argument("directory", help="a sweep's, a study's or a leaderboard's output directory")
    parser.add_argument("--out", help="the page to write (default: DIRECTORY/report.html)")
    parser.add_argument("--hazsim", default="hazsim", help="the hazsim command that replays the mission")
    parser.add_argument("--python", action="append", default=[], help="Python planners the mission needs")
    parser.add_argument("--plugin", action="append", default=[], help="plug-ins the mission needs")
    arguments = parser.parse_args()
    if not os.path.isdir(arguments.directory):
        raise LayoutError(f"{arguments.directory}: no such directory")
    loaders = [item for file in arguments.python for item in ("--python", file)]
    loaders += [item for file in arguments.plugin for item in ("--plugin", file)]
    page = build_report(arguments.directory, arguments.hazsim, loaders)
    out = arguments.out or os.path.join(arguments.directory, "report.html")
    temporary = out + ".tmp"
    with open(temporary, "w", encoding="utf-8") as handle:
        handle.write(page)
    os.replace(temporary, out)  # whole or not at all
    print(out)


if __name__ == "__main__":
    run(main)
