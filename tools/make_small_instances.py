#!/usr/bin/env python3
"""Write scenarios/small/: the pre-registered small instances (5–12 vertices) for the exact planning
solver (`hazsim solve`), their node-link maps and README (python3 standard library only).

    python3 tools/make_small_instances.py               # (re)write scenarios/small/
    python3 tools/make_small_instances.py --out DIR     # write the same files into DIR
    python3 tools/make_small_instances.py --check       # exit 1, one line, if scenarios/small differs

Every instance is chosen by its structure alone. The seed below, the families, their sizes, the
segment layouts, the rule that draws the scenes and the hand-made instances' scenes were all fixed
before any solver or planner run on them; change SEED only to draw another sample, never to pick one.
The draws come from SplitMix64, written out here, so that no Python version changes them.
"""

import argparse
import filecmp
import json
import sys
import tempfile
from collections import deque
from pathlib import Path

SEED = 20261224  # fixed before any run
ROOT = Path(__file__).resolve().parent.parent
SMALL = ROOT / "scenarios" / "small"
SPACING = 5  # metres between neighbouring vertices: the school's corridors are of this order

# The dataset's test split, as `hazsim data scenes` lists it (DatasetLanguageInformation.p: 8 scenes,
# 101 images). Segments may only draw from these.
TEST_SCENES = ("Earthquake/Bar_58", "Earthquake/Office_58", "EscapeFromLA/Sewer_104",
               "TheFinalDestination/BurningRoom_111", "ThePoseidonAdventure/FireWaterStairs_146",
               "Titanic/BoatOutside_233", "Titanic/FancyInterior_59", "Titanic/InitialHit_142")
INTACT = "Titanic/FancyInterior_59"    # all 12 images at ground truth 1
FIRE = "TheFinalDestination/BurningRoom_111"
FLOOD = "EscapeFromLA/Sewer_104"       # mostly level 2–3
WRECK = "Titanic/InitialHit_142"       # mostly level 4–5
MAX_SCENES = 2  # the solver's state count grows with the pool: at most two scenes per segment


class SplitMix64:
    """Vigna's SplitMix64: a tiny generator whose sequence is fixed by its seed alone."""

    MASK = (1 << 64) - 1

    def __init__(self, seed):
        self.state = seed & self.MASK

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & self.MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & self.MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & self.MASK
        return z ^ (z >> 31)

    def below(self, n):
        """Uniform in 0..n-1, by rejection (no modulo bias)."""
        limit = (1 << 64) - (1 << 64) % n
        value = self.next()
        while value >= limit:
            value = self.next()
        return value % n

    def scenes(self):
        """A pool of one or two distinct test scenes, each size and each scene equally likely."""
        count = 1 + self.below(MAX_SCENES)
        left = list(TEST_SCENES)
        return [left.pop(self.below(len(left))) for _ in range(count)]


class Instance:
    """One small instance: its map (vertices, undirected links), starts and segments."""

    def __init__(self, name, family, description, comment=""):
        self.name, self.family, self.description, self.comment = name, family, description, comment
        self.vertices = []   # (id, x, y, room, exit)
        self.links = []      # (source, target), undirected
        self.start = []
        self.segments = []   # [name, vertex ids or "remaining", scenes or None (drawn), comment]

    def vertex(self, x, y, room, exit=False):
        self.vertices.append((len(self.vertices) + 1, x * SPACING, y * SPACING, room, exit))
        return len(self.vertices)

    def chain(self, points, room, exit_last=False):
        """Vertices at the given points, in order, the last an exit if asked."""
        return [self.vertex(x, y, room, exit_last and k == len(points) - 1) for k, (x, y) in enumerate(points)]

    def path(self, ids):
        self.links += list(zip(ids, ids[1:]))

    def segment(self, name, ids, scenes=None, comment=""):
        self.segments.append([name, ids, scenes, comment])

    def exits(self):
        return [v[0] for v in self.vertices if v[4]]


# --- The generated families: structure by rule, scenes by the seeded draw --------------------------

def fork(branches):
    """A start, a hub one arc on, and branches of the given lengths (in vertices, the exit last)."""
    n = 2 + sum(branches)
    kind = "fork" if len(branches) == 2 else f"fork{len(branches)}"
    lengths = " and ".join(map(str, branches))
    inst = Instance(f"small-{kind}-{n}", "decision point",
                    f"Decision point: a start, a hub and {len(branches)} branches of {lengths} vertices to exits "
                    f"({n} vertices)")
    start, hub = inst.vertex(0, 0, "start"), inst.vertex(1, 0, "hub")
    inst.path([start, hub])
    inst.start = [start]
    rows = [1, -1] if len(branches) == 2 else [1, 0, -1]
    chains = []
    for b, (length, row) in enumerate(zip(branches, rows)):
        ids = inst.chain([(2 + k, row) for k in range(length)], f"branch {b + 1}", exit_last=True)
        inst.path([hub] + ids)
        chains.append(ids)
    # A segment per branch, so that the branches can differ; with three (at most 3 segments) the start
    # and hub share the last branch's.
    labels = [f"branch {b + 1} ({length} {'vertex' if length == 1 else 'vertices'})" for b, length in enumerate(branches)]
    if len(branches) == 2:
        inst.segment("start and hub", [start, hub])
    else:
        labels[-1] = "start, hub and " + labels[-1]
    for label, ids in zip(labels, chains[:-1]):
        inst.segment(label, ids)
    inst.segment(labels[-1], "remaining")
    return inst


def ladder(rungs_along, rungs, exits, start, suffix=""):
    """Two parallel rails A and B of `rungs_along` vertices, linked by rungs at the given positions."""
    n = 2 * rungs_along
    inst = Instance(f"small-ladder-{n}{suffix}", "ladder", "")
    rail = {}
    for side, y in (("A", 0), ("B", 1)):
        rail[side] = [inst.vertex(i, y, f"rail {side}", exit=(side, i) in exits) for i in range(rungs_along)]
        inst.path(rail[side])
    for i in rungs:
        inst.path([rail["A"][i], rail["B"][i]])
    inst.start = [rail[start[0]][start[1]]]
    where = ", ".join(f"{s}{i}" for s, i in exits)
    inst.description = (f"Ladder: two rails of {rungs_along} vertices, {len(rungs)} rungs, exits at {where}, "
                        f"start at {start[0]}{start[1]} ({n} vertices)")
    # A segment per rail: the choice a ladder offers is which rail to walk, and when to cross.
    inst.segment("rail A", rail["A"])
    inst.segment("rail B", "remaining")
    return inst


def grid(rows, cols, exits, start, bands, suffix=""):
    """An R x C grid of 4-neighbour links; `bands` are the segments before the remaining one."""
    inst = Instance(f"small-grid-{rows}x{cols}{suffix}", "grid", "")
    ids = {}
    for r in range(rows):
        for c in range(cols):
            ids[r, c] = inst.vertex(c, r, f"r{r}c{c}", exit=(r, c) in exits)
    for (r, c), v in ids.items():
        if c + 1 < cols:
            inst.path([v, ids[r, c + 1]])
        if r + 1 < rows:
            inst.path([v, ids[r + 1, c]])
    inst.start = [ids[start]]
    where = ", ".join(f"r{r}c{c}" for r, c in exits)
    inst.description = (f"Grid {rows}x{cols}: exits at {where}, start at r{start[0]}c{start[1]} "
                        f"({rows * cols} vertices)")
    for name, cells in bands:
        inst.segment(name, [ids[cell] for cell in cells])
    inst.segment("the rest", "remaining")
    return inst


def rooms(corridor, hanging, exits, starts):
    """A corridor of `corridor` vertices with rooms (name, corridor index, vertices, side) off it.

    A room of two vertices is a door vertex on the corridor's side and an inner one behind it. The
    teams start in rooms' inner vertices, as in the school's classrooms."""
    inst = Instance("", "rooms and corridors", "")
    hall = [inst.vertex(i, 0, "corridor", exit=i in exits) for i in range(corridor)]
    inst.path(hall)
    room_ids = {}
    for name, at, size, side in hanging:
        room = inst.chain([(at, side * (k + 1)) for k in range(size)], f"room {name}")
        inst.path([hall[at]] + room)
        room_ids[name] = room
    n = len(inst.vertices)
    inst.name = f"small-rooms-{n}"
    inst.start = [room_ids[name][-1] for name in starts]
    ends = "both ends" if len(exits) == 2 else "one end"
    inst.description = (f"Rooms and corridors: a corridor of {corridor} vertices, exits at {ends}, "
                        f"{len(hanging)} rooms of {'/'.join(str(h[2]) for h in hanging)} vertices, "
                        f"start in room {' or '.join(starts)} ({n} vertices)")
    inst.segment("corridor", hall)
    # The corridor, the (first) start room, the rest: the room one starts in can differ from the others.
    inst.segment(f"room {starts[0]}", room_ids[starts[0]])
    inst.segment("the other rooms", "remaining")
    return inst


def generated():
    """The generated families, in the order their scenes are drawn."""
    return [
        fork([1, 2]), fork([1, 3]), fork([2, 3]), fork([1, 2, 3]),
        ladder(3, [0, 1, 2], [("A", 2), ("B", 2)], ("A", 0)),
        ladder(4, [0, 1, 2, 3], [("A", 3), ("B", 3)], ("A", 0)),
        ladder(5, [0, 1, 2, 3, 4], [("A", 4), ("B", 4)], ("A", 0)),
        ladder(4, [0, 1, 2, 3], [("A", 0), ("B", 3)], ("B", 1), "-diagonal"),
        ladder(5, [0, 2, 4], [("A", 4), ("B", 4)], ("A", 0), "-sparse"),
        grid(2, 3, [(0, 2), (1, 2)], (0, 0), [("row 0", [(0, 0), (0, 1), (0, 2)])]),
        grid(2, 4, [(0, 3), (1, 3)], (0, 0), [("row 0", [(0, c) for c in range(4)])]),
        grid(3, 3, [(0, 2), (2, 2)], (1, 0), [("row 0", [(0, c) for c in range(3)]),
                                               ("row 2", [(2, c) for c in range(3)])]),
        grid(3, 3, [(1, 2), (2, 1)], (0, 0), [("east side", [(0, 2), (1, 2)]),
                                               ("south side", [(2, 0), (2, 1)])], "-sides"),
        grid(3, 4, [(0, 3), (2, 3)], (1, 0), [("row 0", [(0, c) for c in range(4)]),
                                               ("row 2", [(2, c) for c in range(4)])]),
        rooms(3, [("A", 1, 2, 1), ("B", 1, 1, -1)], [0, 2], ["A"]),
        rooms(3, [("A", 0, 2, 1), ("B", 1, 2, -1)], [2], ["A", "B"]),
        rooms(4, [("A", 0, 2, 1), ("B", 1, 1, 1), ("C", 2, 1, -1)], [3], ["A"]),
        rooms(4, [("A", 1, 2, 1), ("B", 2, 2, 1), ("C", 1, 1, -1)], [0, 3], ["A"]),
        rooms(4, [("A", 1, 2, 1), ("B", 2, 2, 1), ("C", 2, 2, -1)], [0, 3], ["A", "C"]),
    ]


# --- Hand-made instances: a known trade-off each, scenes chosen for it ------------------------------
# A pool weighs each scene by its images (semantics §3.2): BurningRoom_111 has 18, FancyInterior_59 12,
# so a vertex of a {fire, intact} segment shows the fire 60 % of the time.

def short_mixed():
    inst = Instance("small-short-mixed-9", "hand-made",
                    "Trade-off: a short way (3 arcs) through a mixed fire/intact segment, a long way (6 arcs) "
                    "through an intact one (9 vertices)",
                    "(a) At the hub the team chooses between two entries of a segment that burns in places\n"
                    "and five entries of the intact interior. Blind, the short way is a gamble; seen from the\n"
                    "hub (range 1), its first vertex tells whether the gamble is good.")
    s, h = inst.vertex(0, 0, "start"), inst.vertex(1, 0, "hub")
    x1, e1 = inst.vertex(2, 0, "short way"), inst.vertex(3, 0, "short way", exit=True)
    longway = inst.chain([(1, 1), (2, 2), (3, 2), (4, 2), (5, 2)], "long way", exit_last=True)
    inst.path([s, h, x1, e1])
    inst.path([h] + longway)
    inst.start = [s]
    inst.segment("short way", [x1, e1], [FIRE, INTACT], "Burning in places: each vertex fire or intact.")
    inst.segment("start, hub and long way", "remaining", [INTACT], "Intact: calm but long.")
    return inst


def dead_end():
    inst = Instance("small-dead-end-10", "hand-made",
                    "Trade-off: a short cul-de-sac (4 arcs) whose exit side is wrecked or burning, a long intact "
                    "way (6 arcs) (10 vertices)",
                    "(b) The spur is the shortest way out and its entrance is intact, so it looks attractive;\n"
                    "but its only way on is its exit side, two vertices of wreck or fire that range 1 shows only\n"
                    "from the entrance. A team that senses danger there walks back (re-entering the junction)\n"
                    "to the long way; a blind one pushes through. Sensing pays by turning back in time.")
    s, j = inst.vertex(0, 0, "start"), inst.vertex(1, 0, "junction")
    p1, p2 = inst.vertex(2, 0, "spur entrance"), inst.vertex(3, 0, "spur exit side")
    e1 = inst.vertex(4, 0, "spur exit side", exit=True)
    longway = inst.chain([(1, -1), (2, -2), (3, -2), (4, -2), (5, -2)], "long way", exit_last=True)
    inst.path([s, j, p1, p2, e1])
    inst.path([j] + longway)
    inst.start = [s]
    inst.segment("spur exit side", [p2, e1], [FIRE, WRECK],
                 "Dangerous: a burning room or a ship's wreck, level 1-2 in only 6 of their 34 images.")
    inst.segment("start, junction, spur entrance and long way", "remaining", [INTACT], "Intact.")
    return inst


def peek():
    inst = Instance("small-peek-10", "hand-made",
                    "Trade-off: step into a lobby to see its two fire/intact wings (3 arcs out) or take the flooded "
                    "corridor (5 arcs) unseen (10 vertices)",
                    "(c) From the start, range 1 shows the lobby and the corridor's first vertex, never the\n"
                    "wings behind the lobby: seeing them takes a committed step. If both wings burn, the team\n"
                    "walks back through the start to the corridor, two entries more than going there at once.\n"
                    "The corridor is flooded (Sewer_104: mostly level 2-3), so it is not free either.")
    s, h = inst.vertex(0, 0, "start"), inst.vertex(1, 0, "lobby")
    x1, y1 = inst.vertex(2, 1, "north wing"), inst.vertex(2, -1, "south wing")
    e1 = inst.vertex(3, 0, "east exit", exit=True)
    corridor = inst.chain([(-k, 0) for k in range(1, 6)], "west corridor", exit_last=True)
    for way in ([s, h, x1, e1], [h, y1, e1], [s] + corridor):
        inst.path(way)
    inst.start = [s]
    inst.segment("wings", [x1, y1], [FIRE, INTACT], "Each wing burning or intact, independently.")
    inst.segment("west corridor", corridor, [FLOOD], "Flooded: moderate danger on every entry.")
    inst.segment("start, lobby and east exit", "remaining", [INTACT], "Intact.")
    return inst


def fire_exit():
    inst = Instance("small-fire-exit-7", "hand-made",
                    "Trade-off: the near exit (2 arcs) behind a burning room, the far one (3 arcs) along a flooded "
                    "corridor (7 vertices)",
                    "(d) Both ways to the west exit cross the burning room (two vertices, either one will do);\n"
                    "the east exit is one arc further along a flooded corridor. BurningRoom_111 is level 5 in 7\n"
                    "of its 18 images but level 1-2 in 5: seen from the start (range 1), a calm fire vertex is\n"
                    "worth taking; blind, the team weighs two entries of fire against three of flood.")
    s = inst.vertex(0, 0, "start")
    f1, f2 = inst.vertex(-1, 1, "burning room"), inst.vertex(-1, -1, "burning room")
    e1 = inst.vertex(-2, 0, "west exit", exit=True)
    east = inst.chain([(1, 0), (2, 0), (3, 0)], "east corridor", exit_last=True)
    for way in ([s, f1, e1], [s, f2, e1], [s] + east):
        inst.path(way)
    inst.start = [s]
    inst.segment("burning room", [f1, f2], [FIRE], "On fire.")
    inst.segment("east corridor", east, [FLOOD], "Flooded: moderate danger.")
    inst.segment("start and west exit", "remaining", [INTACT], "Intact.")
    return inst


def instances():
    """Every instance with its scenes: the generated ones drawn in order, then the hand-made ones."""
    rng = SplitMix64(SEED)
    result = generated()
    for inst in result:
        for seg in inst.segments:
            seg[2] = rng.scenes()
            seg[3] = "Drawn by the seeded rule: one or two distinct test scenes, uniformly."
    result += [short_mixed(), dead_end(), peek(), fire_exit()]
    for index, inst in enumerate(result, start=1):
        inst.seed = SEED * 100 + index
        validate(inst)
    if len({inst.name for inst in result}) != len(result):
        sys.exit("make_small_instances: duplicate instance names")
    return result


def hops_to_exit(inst):
    """Arcs from every vertex to its nearest exit (breadth-first from the exits)."""
    neighbours = {v[0]: [] for v in inst.vertices}
    for a, b in inst.links + [(b, a) for a, b in inst.links]:
        neighbours[a].append(b)
    hops = {e: 0 for e in inst.exits()}
    queue = deque(hops)
    while queue:
        v = queue.popleft()
        for w in neighbours[v]:
            if w not in hops:
                hops[w] = hops[v] + 1
                queue.append(w)
    return hops


def validate(inst):
    """The set's rules, checked before anything is written."""
    def fail(problem):
        sys.exit(f"make_small_instances: {inst.name}: {problem}")
    ids = [v[0] for v in inst.vertices]
    if not 5 <= len(ids) <= 12:
        fail(f"{len(ids)} vertices, not 5-12")
    pairs = [frozenset(link) for link in inst.links]
    if len(set(pairs)) != len(pairs) or any(len(p) != 2 for p in pairs):
        fail("a repeated link or a self-loop")
    hops = hops_to_exit(inst)
    if len(hops) != len(ids):
        fail("a vertex that reaches no exit")
    if any(hops[s] < 2 for s in inst.start):
        fail("a start at or next to an exit")
    named = [v for seg in inst.segments if seg[1] != "remaining" for v in seg[1]]
    if len(set(named)) != len(named) or inst.segments[-1][1] != "remaining" or len(set(named)) == len(ids):
        fail("segments overlap, or the last is not a non-empty 'remaining'")
    if not 2 <= len(inst.segments) <= 3 or any(not 1 <= len(seg[2]) <= MAX_SCENES
                                                or not set(seg[2]) <= set(TEST_SCENES) for seg in inst.segments):
        fail("not 2-3 segments of 1-2 test scenes each")


# --- Writing ----------------------------------------------------------------------------------------

def map_json(inst):
    """The node-link map, one node or link a line."""
    nodes = [json.dumps({"id": vid, "x": x, "y": y, "room": room, **({"exit": True} if exit else {})},
                        ensure_ascii=False) for vid, x, y, room, exit in inst.vertices]
    links = [json.dumps({"source": a, "target": b}) for a, b in inst.links]
    return ('{"directed": false,\n "nodes": [\n  ' + ",\n  ".join(nodes) + "\n ],\n"
            ' "links": [\n  ' + ",\n  ".join(links) + "\n ]}\n")


def toml_list(values):
    return "[" + ", ".join(json.dumps(v, ensure_ascii=False) for v in values) + "]"


def scenario_toml(inst):
    n = len(inst.vertices)
    lines = [f"# {inst.name}: a pre-registered small instance ({inst.family}) for the exact planning solver.",
             "# Written by tools/make_small_instances.py (seed 20261224, fixed before any run): do not edit; change",
             "# the generator and run it again (`python3 tools/make_small_instances.py --check` compares).",
             "# The map is undirected; its exits are the map's `exit` vertices: "
             + ", ".join(str(e) for e in inst.exits()) + "."]
    if inst.comment:
        lines += ["#"] + ["# " + line for line in inst.comment.splitlines()]
    lines += [f"name = {json.dumps(inst.name)}",
              f"description = {json.dumps(inst.description, ensure_ascii=False)}",
              f"seed = {inst.seed}   # {SEED} * 100 + its place in the set",
              "runs = 1000", "taus = [1, 2, 3, 4]",
              'world = "per-transition"  # a fresh danger draw at every entry, the paper\'s model',
              'images = "per-run"        # every run draws each vertex\'s image from its segment\'s pool',
              f"start = {inst.start[0] if len(inst.start) == 1 else toml_list(inst.start)}"
              + ("" if len(inst.start) == 1 else "   # one drawn per run"),
              f"step_cap = {4 * n}   # 4 x {n} vertices",
              "", "[map]", f'file = "maps/{inst.name}.json"   # relative to this file\'s directory']
    for name, ids, scenes, comment in inst.segments:
        lines += ["", "[[segments]]", f"# {comment}", f"name = {json.dumps(name)}",
                  f"vertices = {json.dumps(ids) if ids == 'remaining' else toml_list(ids)}",
                  f"scenes = {toml_list(scenes)}"]
    lines += ["", "[[planners]]", 'name = "risk-aware"',
              'modalities = ["no-sensor", "vision", "L-1", "VL-1", "oracle"]',
              "", "[[planners]]", "# The baseline: the fewest arcs to the nearest exit, blind to danger.",
              'name = "shortest-path"', 'metric = "hops"', 'modalities = ["no-sensor"]']
    return "\n".join(lines) + "\n"


README_HEAD = """# scenarios/small/

The pre-registered set of small instances for the exact planning solver (`hazsim solve`, docs/semantics.md,
"The planning limit"): {count} scenarios of 5–12 vertices on undirected maps made by the project
(`maps/*.json`, node-link JSON, not external data); every vertex reaches an exit, no start is at or next
to an exit. Every file here is written by `python3 tools/make_small_instances.py`;
`python3 tools/make_small_instances.py --check` exits 1 with one line if they differ from what it writes.

**Pre-registration.** The seed ({seed}, a constant at the top of the script), the families, their sizes
and layouts, the segments, the rule that draws the scenes and the hand-made instances' scenes were all
fixed before any solver or planner run on these instances, by structure only. The only runs before the
set was committed were 20-run sweeps checking that every file loads and runs (their success rates were
not read); nothing was changed after them. Change the seed only to draw another sample, never to pick one.

**Families.** *Decision points*: a start, a hub one arc on, two or three branches of different lengths to
exits. *Ladders*: two rails with rungs, two exits (the far ends, or opposite corners). *Grids*: 2x3, 2x4,
3x3 (twice), 3x4, exits on corners or sides. *Rooms and corridors*: a corridor of 3–4 vertices with 2–3
dead-end rooms of 1–2 vertices (the teams start in a room's inner vertex), exits at both ends or one.
*Hand-made*, a known trade-off each, explained in its file: (a) `small-short-mixed-9`, a short way through
a mixed-danger segment against a long intact one; (b) `small-dead-end-10`, a short cul-de-sac whose exit
side is dangerous and seen only from inside it; (c) `small-peek-10`, a lobby whose wings range 1 shows
only after stepping in; (d) `small-fire-exit-7`, two exits, the nearer behind a fire scene.

**Scenes**, all from the dataset's test split (8 scenes, 101 images). In the generated families each
segment's pool is drawn from the script's SplitMix64 stream: one or two distinct scenes (equally likely),
each of the 8 equally likely; never more than two, since the solver's cost grows with the pool. The
hand-made ones were chosen for their trade-off: intact `Titanic/FancyInterior_59`, fire
`TheFinalDestination/BurningRoom_111`, flood `EscapeFromLA/Sewer_104`, wreck `Titanic/InitialHit_142`.

**Every scenario**: `seed` = {seed} × 100 + its number below, 1000 runs, τ = 1–4, `per-transition`
world, `per-run` images, `step_cap` = 4 × its vertices, `[map] file = "maps/NAME.json"` (relative to
the scenario file's directory), 2–3 segments (the last `"remaining"`), planners `risk-aware` (no-sensor,
vision, L-1, VL-1, oracle) and `shortest-path` (hops). The solver takes no-sensor, vision, full-knowledge
and oracle: `hazsim solve scenarios/small/small-ladder-6.toml --modality no-sensor --tau 3`.

| # | scenario | family | vertices | links | starts | exits | segments: scenes |
| ---: | --- | --- | ---: | ---: | --- | --- | --- |
"""


def readme(all_instances):
    rows = []
    for index, inst in enumerate(all_instances, start=1):
        segs = "; ".join(f"{seg[0]}: {', '.join(seg[2])}" for seg in inst.segments)
        rows.append(f"| {index} | `{inst.name}` | {inst.family} | {len(inst.vertices)} | {len(inst.links)} | "
                    f"{', '.join(map(str, inst.start))} | {', '.join(map(str, inst.exits()))} | {segs} |")
    return README_HEAD.format(count=len(all_instances), seed=SEED) + "\n".join(rows) + "\n"


def write_all(out):
    """Every file of the set, written under `out`; returns their paths relative to it."""
    all_instances = instances()
    files = {"README.md": readme(all_instances)}
    for inst in all_instances:
        files[f"{inst.name}.toml"] = scenario_toml(inst)
        files[f"maps/{inst.name}.json"] = map_json(inst)
    (out / "maps").mkdir(parents=True, exist_ok=True)
    for relative, text in files.items():
        (out / relative).write_text(text, encoding="utf-8")
    return sorted(files)


def check():
    """Regenerate into a temporary directory; the committed set must match it file for file."""
    with tempfile.TemporaryDirectory() as tmp:
        expected = write_all(Path(tmp))
        present = [p.relative_to(SMALL).as_posix() for p in SMALL.rglob("*") if p.is_file()]
        problems = [f"{f} differs or is missing" for f in expected
                    if f not in present or not filecmp.cmp(Path(tmp) / f, SMALL / f, shallow=False)]
        problems += [f"{f} is not generated" for f in sorted(present) if f not in expected]
    if problems:
        print(f"scenarios/small does not match tools/make_small_instances.py: {'; '.join(problems)}")
        return 1
    print(f"scenarios/small matches tools/make_small_instances.py ({len(expected)} files)")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=SMALL, help="directory to write (default: scenarios/small)")
    parser.add_argument("--check", action="store_true", help="compare scenarios/small with a fresh generation")
    args = parser.parse_args()
    if args.check:
        return check()
    print(f"wrote {len(write_all(args.out))} files into {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
