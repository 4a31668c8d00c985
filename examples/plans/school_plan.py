#!/usr/bin/python3
"""The school of the paper as a floor plan, and its derived map against the authors' graph.

    school_plan.py plan DATA_DIR PLAN.geojson     # the plan, from the data directory's room rectangles
    hazsim map from-plan PLAN.geojson --out MAP.json
    school_plan.py compare DATA_DIR MAP.json      # rooms and adjacency against the authors' graph

The plan is made, never committed: its rooms are the rectangles of the authors' floor plan
(`school_graph/School_Image_Coordinates.txt` in the data directory: Cafe, the hallways H1–H3,
classrooms A–G, the gym), which are data. The rules that add what the rectangles do not say:
  - a door at the middle of every wall two rooms share (a shared wall is a stretch of positive
    length where two rectangles' sides lie on one line);
  - the exits are iros22's (scenarios/iros22.toml, `exits = [1, 54]`): each at the point of its
    room's outer wall nearest to the exit vertex (vertex 1 from the authors' vertex file, the gym
    door 54 from the scenario's `[[map.vertices]]`).
`compare` puts every vertex of the authors' graph (School_Image_VGraph/EGraph_original.txt) in the
room whose rectangle holds it, calls two rooms adjacent when a link joins their vertices, and prints
the rooms and the adjacent pairs of both maps, with every difference. Standard library only.
"""

import json
import os
import re
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EPSILON = 1e-9


def rectangles(data):
    """{room: (x0, y0, x1, y1)} from the authors' coordinates file (title line, column line, rows)."""
    path = os.path.join(data, "school_graph", "School_Image_Coordinates.txt")
    rooms = {}
    with open(path, encoding="utf-8") as handle:
        for line in handle.read().splitlines()[2:]:
            if not line.strip():
                continue
            corners = [(float(x), float(y)) for x, y in re.findall(r"\(([-\d.]+),\s*([-\d.]+)\)", line)][:4]
            xs, ys = [c[0] for c in corners], [c[1] for c in corners]
            rooms[line.split()[0]] = (min(xs), min(ys), max(xs), max(ys))
    return rooms


def shared_walls(a, b):
    """The stretches of wall two rectangles share, as ((x, y), (x, y)) segments."""
    walls = []
    for x in (a[0], a[2]):
        for other in (b[0], b[2]):
            low, high = max(a[1], b[1]), min(a[3], b[3])
            if abs(x - other) < EPSILON and high - low > EPSILON:
                walls.append(((x, low), (x, high)))
    for y in (a[1], a[3]):
        for other in (b[1], b[3]):
            low, high = max(a[0], b[0]), min(a[2], b[2])
            if abs(y - other) < EPSILON and high - low > EPSILON:
                walls.append(((low, y), (high, y)))
    return walls


def authors_vertices(data):
    with open(os.path.join(data, "school_graph", "School_Image_VGraph_original.txt"), encoding="utf-8") as handle:
        rows = [line.split() for line in handle.read().splitlines()[2:] if line.strip()]
    return {row[0]: (float(row[1]), float(row[2])) for row in rows}


def authors_links(data):
    with open(os.path.join(data, "school_graph", "School_Image_EGraph_original.txt"), encoding="utf-8") as handle:
        rows = [line.split() for line in handle.read().splitlines()[2:] if line.strip()]
    return [(row[1], row[2]) for row in rows]


def room_of(point, rooms):
    inside = [name for name, (x0, y0, x1, y1) in rooms.items()
              if x0 - EPSILON <= point[0] <= x1 + EPSILON and y0 - EPSILON <= point[1] <= y1 + EPSILON]
    return inside[0] if len(inside) == 1 else None


def iros22_exits(data):
    """The exit points of iros22.toml: (id, x, y) of vertex 1 (the authors' file) and 54 (the scenario)."""
    with open(os.path.join(ROOT, "scenarios", "iros22.toml"), "rb") as handle:
        scenario = tomllib.load(handle)
    added = {str(v["id"]): (v["x"], v["y"]) for v in scenario.get("map", {}).get("vertices", [])}
    known = authors_vertices(data)
    return [(str(e), *(added.get(str(e)) or known[str(e)])) for e in scenario["exits"]]


def nearest_outer_wall_point(point, room, rooms):
    """The point of the room's boundary nearest to `point`, on a side no other room shares there."""
    x0, y0, x1, y1 = rooms[room]
    candidates = [(x0, min(max(point[1], y0), y1)), (x1, min(max(point[1], y0), y1)),
                  (min(max(point[0], x0), x1), y0), (min(max(point[0], x0), x1), y1)]
    outer = [c for c in candidates
             if all(not on_rectangle_side(c, rooms[other]) for other in rooms if other != room)]
    return min(outer, key=lambda c: (c[0] - point[0]) ** 2 + (c[1] - point[1]) ** 2)


def on_rectangle_side(point, rectangle):
    x0, y0, x1, y1 = rectangle
    on_x = (abs(point[0] - x0) < EPSILON or abs(point[0] - x1) < EPSILON) and y0 - EPSILON <= point[1] <= y1 + EPSILON
    on_y = (abs(point[1] - y0) < EPSILON or abs(point[1] - y1) < EPSILON) and x0 - EPSILON <= point[0] <= x1 + EPSILON
    return on_x or on_y


def feature(properties, geometry):
    return {"type": "Feature", "properties": properties, "geometry": geometry}


def make_plan(data):
    rooms = rectangles(data)
    features = []
    for name, (x0, y0, x1, y1) in rooms.items():
        ring = [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
        features.append(feature({"kind": "room", "name": name}, {"type": "Polygon", "coordinates": [ring]}))
    names = list(rooms)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            for (ax, ay), (bx, by) in shared_walls(rooms[a], rooms[b]):
                features.append(feature({"kind": "door"}, {"type": "Point", "coordinates": [(ax + bx) / 2, (ay + by) / 2]}))
    for exit_id, x, y in iros22_exits(data):
        room = room_of((x, y), rooms)
        wall = nearest_outer_wall_point((x, y), room, rooms)
        features.append(feature({"kind": "exit", "name": f"exit {exit_id}"}, {"type": "Point", "coordinates": list(wall)}))
    return {"type": "FeatureCollection", "name": "school (from the authors' room rectangles)", "features": features}


def pairs(links):
    return {tuple(sorted(pair)) for pair in links if pair[0] != pair[1]}


def compare(data, map_file):
    """The comparison as lines of text, and whether rooms and adjacency agree."""
    rooms = rectangles(data)
    with open(map_file, encoding="utf-8") as handle:
        derived = json.load(handle)
    room_of_vertex = {node["id"]: node.get("room", "") for node in derived["nodes"]}
    # A door vertex has no room: two rooms are adjacent in the plan's map when one door joins them.
    neighbours = {}
    for link in derived["links"]:
        for a, b in ((link["source"], link["target"]), (link["target"], link["source"])):
            neighbours.setdefault(a, set()).add(b)
    plan_rooms = {room for room in room_of_vertex.values() if room}
    plan_pairs = pairs((room_of_vertex[a], room_of_vertex[b]) for door, rooms_around in neighbours.items()
                       if not room_of_vertex[door] for a in rooms_around for b in rooms_around
                       if room_of_vertex[a] and room_of_vertex[b])
    vertices = authors_vertices(data)
    placed = {v: room_of(p, rooms) for v, p in vertices.items()}
    unplaced = sorted(v for v, room in placed.items() if room is None)
    authors_rooms = {room for room in placed.values() if room}
    authors_pairs = pairs((placed[a], placed[b]) for a, b in authors_links(data) if placed[a] and placed[b])
    show = lambda items: ", ".join("–".join(p) if isinstance(p, tuple) else p for p in sorted(items)) or "none"
    lines = [
        f"rooms: the plan's map {len(plan_rooms)}, the authors' graph {len(authors_rooms)} "
        f"({len(vertices) - len(unplaced)} of its {len(vertices)} vertices lie in a room"
        + (f"; not in one: {', '.join(unplaced)})" if unplaced else ")"),
        f"  in the plan only: {show(plan_rooms - authors_rooms)}; in the authors' graph only: {show(authors_rooms - plan_rooms)}",
        f"adjacent rooms: the plan's map {len(plan_pairs)} pairs (its doors), the authors' graph {len(authors_pairs)} "
        f"(rooms whose vertices a link joins); in both {len(plan_pairs & authors_pairs)}",
        f"  in the plan only: {show(plan_pairs - authors_pairs)}; in the authors' graph only: {show(authors_pairs - plan_pairs)}",
        f"vertices: the plan's map {len(derived['nodes'])} (a centre per room, a vertex per door and exit), the authors' "
        f"graph {len(vertices)} (several per room); links {len(derived['links'])} and {len(authors_links(data))}",
    ]
    return lines, plan_rooms == authors_rooms and plan_pairs == authors_pairs


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("plan", "compare"):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        print("usage: school_plan.py plan DATA_DIR PLAN.geojson | compare DATA_DIR MAP.json", file=sys.stderr)
        sys.exit(2)
    command, data, path = sys.argv[1:]
    if command == "plan":
        with open(path, "w", encoding="utf-8") as handle:
            json.dump(make_plan(data), handle, indent=1)
            handle.write("\n")
        print(path)
        return
    lines, agree = compare(data, path)
    print("\n".join(lines))
    print("the plan's map has the authors' rooms and adjacency" if agree else "the maps DIFFER (above)")


if __name__ == "__main__":
    main()
