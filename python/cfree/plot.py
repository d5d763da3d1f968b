"""Drawing scenes, trees, roadmaps and paths with matplotlib (optional: ``pip install matplotlib``).

    import cfree, cfree.plot
    scene = cfree.Scene.load("scenes/maze.toml")
    r = cfree.plan(scene, planner="prm", seed=1)
    ax = cfree.plot.result(scene, r)          # obstacles, roadmap, path, robot along it
    ax.figure.savefig("maze.png")

Scenes are drawn from above (3D scenes projected on the xy plane), as ``cfree plan --png``
draws them. Every function takes an optional ``ax`` and returns the axes it drew on.

``view(scene, result)`` is the interactive 3D viewer instead (no matplotlib needed): the page
``cfree plan --html`` writes, shown inline in Jupyter or saved as one offline HTML file.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("cfree.plot needs matplotlib: pip install matplotlib") from e
    _, ax = plt.subplots(figsize=(6, 6))
    return ax


def _polygon(ax: Any, pts: np.ndarray, **kw: Any) -> None:
    from matplotlib.patches import Polygon

    ax.add_patch(Polygon(np.asarray(pts)[:, :2], closed=True, **kw))


def scene(sc: Any, ax: Any = None) -> Any:
    """Obstacles (grey), the robot at the start (green) and at the goal (red)."""
    ax = _axes(ax)
    (x0, y0), (x1, y1) = sc.extent
    for fp in sc.footprints():
        _polygon(ax, fp, facecolor="0.35", edgecolor="none")
    for q, color in ((sc.start, "tab:green"), (sc.goal, "tab:red")):
        for fp in sc.robot_footprints(q):
            _polygon(ax, fp, facecolor=color, alpha=0.6, edgecolor="black")
    pad = 0.02 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_title(sc.name)
    return ax


def tree(result: Any, ax: Any = None, **kw: Any) -> Any:
    """The planner's tree or roadmap: its edges as thin lines (straight, in x and y)."""
    from matplotlib.collections import LineCollection

    ax = _axes(ax)
    pd = result.planner_data
    v, e = pd["vertices"], pd["edges"]
    if len(e):
        segs = np.stack([v[e[:, 0], :2], v[e[:, 1], :2]], axis=1)
        ax.add_collection(LineCollection(segs, colors=kw.pop("color", "tab:blue"), linewidths=kw.pop("lw", 0.4),
                                         alpha=kw.pop("alpha", 0.5), **kw))
    return ax


def path(result: Any, ax: Any = None, space: Any = None, step: float | None = None, **kw: Any) -> Any:
    """The path; with ``space`` it follows the space's geodesics (curves for cars)."""
    ax = _axes(ax)
    p = result.path
    if len(p) == 0:
        return ax
    if space is not None:
        step = step or 0.004 * space.max_extent
        dense = [p[0]]
        for a, b in zip(p[:-1], p[1:]):
            n = max(1, int(np.ceil(space.distance(a, b) / step)))
            dense += [space.interpolate(a, b, i / n) for i in range(1, n + 1)]
        p = np.asarray(dense)
    ax.plot(p[:, 0], p[:, 1], color=kw.pop("color", "tab:red"), lw=kw.pop("lw", 2.0), **kw)
    return ax


def result(sc: Any, res: Any, ax: Any = None, show_tree: bool = True, robots: int = 12) -> Any:
    """The scene, the tree or roadmap, the path, and the robot's outline ``robots`` times
    along it."""
    ax = scene(sc, ax)
    if show_tree:
        tree(res, ax)
    if res.solved:
        path(res, ax, space=sc.space)
        p = res.path
        for q in p[np.linspace(0, len(p) - 1, min(robots, len(p))).astype(int)]:
            for fp in sc.robot_footprints(list(q)):
                _polygon(ax, fp, facecolor="none", edgecolor="tab:orange", lw=0.8)
    ax.set_title(f"{sc.name}: {res.stats['planner']} — {'solved' if res.solved else 'not solved'}"
                 f", {res.stats['vertices']} vertices, length {res.length:.3f}")
    return ax


def _se2(pose: Any) -> tuple[float, float, float]:
    p = np.asarray(pose, dtype=float)
    if p.shape == (3,):
        return float(p[0]), float(p[1]), float(p[2])
    if p.shape == (3, 3):
        return float(p[0, 2]), float(p[1, 2]), float(np.arctan2(p[1, 0], p[0, 0]))
    raise ValueError(f"pose: shape {p.shape} is not (3,) = (x, y, theta) or a 3x3 matrix")


def shapes(parts: Any, ax: Any = None, pose: Any = None, segments: int = 48, **kw: Any) -> Any:
    """2D shapes (``cfree.Circle``, ``Rectangle``, ``Polygon``, ``Capsule2D``, ``Segment2D``)
    from a list of (shape, pose) pairs — the obstacles given to ``cfree.World``, or a robot's
    parts, then placed at the body pose ``pose`` = (x, y, θ). Solid shapes are patches
    (``facecolor`` grey by default), segments and points are lines and dots."""
    ax = _axes(ax)
    bx, by, bt = _se2(pose) if pose is not None else (0.0, 0.0, 0.0)
    c, s = np.cos(bt), np.sin(bt)
    rot = np.array([[c, -s], [s, c]])
    face = kw.pop("facecolor", "0.35")
    edge = kw.pop("edgecolor", "none")
    for i, part in enumerate(parts):
        try:
            shape, part_pose = part
        except (TypeError, ValueError) as e:
            raise TypeError(f"parts[{i}]: expected a (shape, pose) pair, got {part!r}") from e
        if not hasattr(shape, "outline"):
            raise TypeError(f"parts[{i}]: {shape!r} is not a 2D shape (cfree.Shape2D)")
        pts = shape.outline(part_pose, segments) @ rot.T + (bx, by)
        if len(pts) == 1:
            ax.plot(pts[:, 0], pts[:, 1], "o", color=edge if edge != "none" else face, ms=3)
        elif len(pts) == 2:
            ax.plot(pts[:, 0], pts[:, 1], color=edge if edge != "none" else face, lw=kw.get("lw", 1.5))
        else:
            _polygon(ax, pts, facecolor=face, edgecolor=edge, **kw)
    ax.set_aspect("equal")
    ax.autoscale_view()
    return ax


def samples(pts: Any, dispersion: bool = True, ax: Any = None, lower: Any = None, upper: Any = None,
            **kw: Any) -> Any:
    """The lecture's sampling picture: a 2D point set in its box (default the unit square)
    and, with ``dispersion``, its largest empty ball (the dispersion's witness) as a circle,
    with the dispersion in the title."""
    from cfree import largest_empty_ball
    from matplotlib.patches import Circle, Rectangle

    p = np.asarray(pts, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"pts: shape {p.shape} is not (n, 2)")
    lo = np.zeros(2) if lower is None else np.asarray(lower, dtype=float)
    hi = np.ones(2) if upper is None else np.asarray(upper, dtype=float)
    ax = points(p, ax, **kw)
    ax.add_patch(Rectangle(lo, *(hi - lo), fill=False, edgecolor="0.5", lw=0.8))
    if dispersion:
        center, r, exact = largest_empty_ball(p, list(lo), list(hi))
        ax.add_patch(Circle(center, r, fill=False, edgecolor="tab:red", lw=1.2))
        ax.plot([center[0]], [center[1]], "+", color="tab:red")
        ax.set_title(f"{len(p)} samples, dispersion {r:.4f}{'' if exact else ' (lower bound)'}")
    pad = 0.02 * float(max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    return ax


def points(pts: Any, ax: Any = None, **kw: Any) -> Any:
    """A 2D point set (e.g. ``cfree.halton(500, 2)``) as dots."""
    ax = _axes(ax)
    p = np.asarray(pts, dtype=float)
    ax.scatter(p[:, 0], p[:, 1], s=kw.pop("s", 4), **kw)
    ax.set_aspect("equal")
    return ax


class View:
    """The interactive viewer page of a plan (``cfree.plot.view``): one self-contained HTML
    document (three.js and the data inlined; it works offline). In Jupyter it shows inline
    (``_repr_html_``, in a sandboxed iframe); ``save(path)`` writes the file that
    ``cfree plan --html`` writes; ``html`` is the page's text."""

    def __init__(self, html: str, height: int = 560):
        self.html = html
        self.height = int(height)

    def save(self, path: Any) -> Any:
        """Writes the page to ``path`` (UTF-8) and returns the path."""
        from pathlib import Path

        p = Path(path)
        p.write_text(self.html, encoding="utf-8")
        return p

    def _repr_html_(self) -> str:
        import html as _html

        return (
            f'<iframe srcdoc="{_html.escape(self.html, quote=True)}" sandbox="allow-scripts" '
            f'style="width: 100%; height: {self.height}px; border: 0;"></iframe>'
        )

    def __repr__(self) -> str:
        return f"<cfree.plot.View: {len(self.html)} bytes of HTML; .save(path) writes it>"


def view(sc: Any, res: Any, caption: str | None = None, height: int = 560) -> View:
    """The interactive 3D viewer of ``res`` (a ``cfree.plan`` result) on scene ``sc``: the
    obstacles, the robot animated along the path (time slider, play/pause), the tree or
    roadmap, the start and the goal; orbit, pan and zoom with the mouse. ``caption`` replaces
    the line under the title (default: the planner and the result); ``height`` is the inline
    frame's height in pixels."""
    from cfree._cfree import _view_html

    return View(_view_html(sc, res, caption), height)
