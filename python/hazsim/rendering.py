"""Drawing a stepped mission (hazsim.Env.render): the map with each vertex coloured by the team's
ŝ (red 0 → green 1), unobserved vertices hatched, the exits as squares, the path walked so far
and where the team stands. Positions are the map's; a map without them is laid out spectrally
from its links (the Laplacian's second and third eigenvectors)."""

import numpy as np

FIGURE_SIZE = (6.4, 4.8)  # inches at 100 dpi: a 640 × 480 image
DPI = 100


def positions(graph) -> np.ndarray:
    """V × 2: the map's coordinates, else a spectral layout of its links (deterministic: numpy's
    symmetric eigensolver, each axis signed so that its largest-magnitude entry is positive)."""
    given = [graph.position(v) for v in range(len(graph))]
    if all(p is not None for p in given):
        return np.array(given, dtype=float).reshape(len(graph), 2)
    count = len(graph)
    if count < 3:
        return np.column_stack([np.arange(count, dtype=float), np.zeros(count)])
    source, target, _ = graph.arcs()
    adjacency = np.zeros((count, count))
    adjacency[source, target] = adjacency[target, source] = 1.0
    np.fill_diagonal(adjacency, 0.0)
    _, vectors = np.linalg.eigh(np.diag(adjacency.sum(axis=1)) - adjacency)
    layout = vectors[:, 1:3].copy()
    for axis in range(2):
        if layout[np.argmax(np.abs(layout[:, axis])), axis] < 0:
            layout[:, axis] *= -1
    return layout


class MissionRenderer:
    """One figure, redrawn at every call: off-screen (an RGB array) or in a window (human)."""

    def __init__(self, graph, human: bool, fps: int):
        import matplotlib

        self.human, self.fps = human, fps
        self.where = positions(graph)
        source, target, _ = graph.arcs()
        self.links = [(a, b) for a, b in zip(source.tolist(), target.tolist()) if a < b or not graph.directed]
        self.exits = list(graph.exits)
        if human:
            import matplotlib.pyplot as plt

            self.figure = plt.figure(figsize=FIGURE_SIZE, dpi=DPI)
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            self.figure = Figure(figsize=FIGURE_SIZE, dpi=DPI)
            FigureCanvasAgg(self.figure)
        self.colours = matplotlib.colormaps["RdYlGn"]

    def draw(self, observation, path, end, title):
        figure = self.figure
        figure.clear()
        axis = figure.add_axes((0.02, 0.02, 0.96, 0.86))
        axis.set_axis_off()
        axis.set_aspect("equal", adjustable="datalim")
        x, y = self.where[:, 0], self.where[:, 1]
        for a, b in self.links:
            axis.plot([x[a], x[b]], [y[a], y[b]], color="0.8", linewidth=0.8, zorder=1)
        if observation is not None:
            observed = np.asarray(observation["observed"]).astype(bool)
            survival = np.asarray(observation["survival"])
            for seen, style in ((True, dict(edgecolors="black", linewidths=0.6)),
                                (False, dict(edgecolors="0.4", linewidths=0.5, hatch="/////"))):
                chosen = observed == seen
                if chosen.any():
                    axis.scatter(x[chosen], y[chosen], c=survival[chosen], cmap=self.colours, vmin=0.0, vmax=1.0,
                                 s=40, zorder=3, **style)
            if len(path) > 1:
                axis.plot(x[path], y[path], color="tab:blue", linewidth=2.4, alpha=0.6, zorder=2)
            current = path[-1]
            axis.scatter([x[current]], [y[current]], s=220, facecolors="none", edgecolors="tab:blue",
                         linewidths=2.4, zorder=4)
        axis.scatter(x[self.exits], y[self.exits], marker="s", s=120, facecolors="none", edgecolors="black",
                     linewidths=1.4, zorder=4)
        status = "" if end is None else f" — ended: {end}"
        step = "" if observation is None else f" · step {int(observation['step'])}"
        figure.suptitle(f"{title}{step}{status}\ncolour: ŝ (red 0, green 1); hatched: not yet observed; "
                        "squares: exits", fontsize=8)
        if self.human:
            import matplotlib.pyplot as plt

            plt.pause(1.0 / self.fps)
            return None
        figure.canvas.draw()
        return np.asarray(figure.canvas.buffer_rgba())[..., :3].copy()

    def close(self):
        if self.human:
            import matplotlib.pyplot as plt

            plt.close(self.figure)
