"""Bird's-eye PNG of a scene: rooms tinted by type, walls, glass, objects, target, start, trajectory."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cogexplore.plugins.env.sim.world import World

ROOM_TINTS = {
    "office": "#cfe0f5", "hallway": "#eeeeee", "classroom": "#f7e6c4", "lobby": "#e8dcf5",
    "kitchen": "#d6f0d6", "bathroom": "#cdeff2", "lounge": "#f5d5d5", "outdoor": "#c7e3b0",
    "conference": "#dcd8f0", "library": "#efe0cf", "storage": "#dddddd", "bedroom": "#f2e0ea",
    "living room": "#f5e2cc", "gym": "#e6e6c8",
}


def render_world(world: World, path: Path, *, targets: list[str] | None = None, start=None,
                 trajectory: np.ndarray | dict[str, np.ndarray] | None = None, title: str | None = None,
                 dpi: int = 110, bare: bool = False) -> Path:
    """Draw ``world`` to ``path`` (PNG). ``targets``: ids of objects to highlight; ``start``: Pose.

    ``trajectory`` is one path or several labelled ones (overlays in reports). ``bare`` draws the
    map alone, edge to edge over ``world.bounds`` (no axes, legend or title), for replays that
    draw on top of it.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch, Polygon, Rectangle
    from matplotlib.transforms import Affine2D

    x0, y0, x1, y1 = world.bounds
    aspect = (y1 - y0) / max(x1 - x0, 1e-6)
    fig_w = 10.0
    fig, ax = plt.subplots(figsize=(fig_w, max(3.0, fig_w * aspect) + 0.6))
    seen_types = {}
    for room in world.rooms:
        poly = np.array(room.polygon)
        ax.add_patch(Polygon(poly, closed=True, facecolor=ROOM_TINTS.get(room.type, "#f0f0f0"),
                             edgecolor="none", zorder=1))
        seen_types[room.type] = ROOM_TINTS.get(room.type, "#f0f0f0")
        c = poly.mean(axis=0)
        ax.text(c[0], c[1], room.name, fontsize=6.5, ha="center",
                va="center", color="#555555", zorder=2)
    for wp in world.wall_pieces:
        if wp.z0 >= world.body.height_m and not wp.glass:
            continue  # lintels above doorways
        xs, ys = [wp.a[0], wp.b[0]], [wp.a[1], wp.b[1]]
        if wp.glass:
            ax.plot(xs, ys, color="#2aa8d8", lw=2.2, solid_capstyle="butt", zorder=4)
        else:
            lw = 1.4 if wp.z1 > 1.5 else 0.9
            ax.plot(xs, ys, color="#222222" if wp.z1 > 1.5 else "#6b8e23", lw=lw, solid_capstyle="projecting",
                    zorder=3)
    highlight = set(targets or [])
    for o in world.objects:
        col = np.array(o.colour) / 255.0
        if o.shape == "cylinder":
            patch = Circle((o.x, o.y), o.size[0] / 2, facecolor=col, edgecolor="#333333", lw=0.3, zorder=5)
        else:
            patch = Rectangle((o.x - o.size[0] / 2, o.y - o.size[1] / 2), o.size[0], o.size[1], facecolor=col,
                              edgecolor="#333333", lw=0.3, zorder=5 if o.on in ("floor", "wall") else 6)
            patch.set_transform(Affine2D().rotate_around(o.x, o.y, o.yaw) + ax.transData)
        ax.add_patch(patch)
        if o.id in highlight:
            ax.add_patch(Circle((o.x, o.y), 1.0, facecolor="none", edgecolor="red", lw=1.2, ls="--", zorder=7))
            ax.plot([o.x], [o.y], marker="*", color="red", ms=11, mec="black", mew=0.5, zorder=8)
            ax.annotate(o.cls, (o.x, o.y), xytext=(6, 6), textcoords="offset points", fontsize=7, color="red",
                        zorder=8)
    paths = trajectory if isinstance(trajectory, dict) else {"trajectory": trajectory}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"] if len(paths) > 1 else ["#1f4fd8"]
    traj_handles = []
    for k, (label, tr) in enumerate(paths.items()):
        if tr is None or len(tr) == 0:
            continue
        tr = np.asarray(tr)
        col = colours[k % len(colours)]
        ax.plot(tr[:, 0], tr[:, 1], color=col, lw=1.3, zorder=9, alpha=0.85 if len(paths) > 1 else 1.0)
        ax.plot([tr[-1, 0]], [tr[-1, 1]], marker="o", color=col, ms=5, zorder=9)
        traj_handles.append(Line2D([], [], color=col, lw=1.3, label=label))
    if start is not None:
        ax.plot([start.x], [start.y], marker="o", color="#10a010", ms=8, mec="black", mew=0.6, zorder=10)
        ax.arrow(start.x, start.y, 0.9 * math.cos(start.yaw), 0.9 * math.sin(start.yaw), width=0.08,
                 color="#10a010", zorder=10, length_includes_head=True)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if bare:
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_position((0.0, 0.0, 1.0, 1.0))
        ax.set_axis_off()
        fig.set_size_inches(fig_w, fig_w * aspect)
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        return path
    handles = [Patch(facecolor=c, edgecolor="#999999", label=t) for t, c in seen_types.items()]
    handles += [Line2D([], [], color="#222222", lw=1.4, label="wall"),
                Line2D([], [], color="#2aa8d8", lw=2.2, label="glass")]
    if highlight:
        handles.append(Line2D([], [], marker="*", color="red", ls="none", label="target"))
    if start is not None:
        handles.append(Line2D([], [], marker="o", color="#10a010", ls="none", label="start"))
    if len(traj_handles) > 1:
        handles += traj_handles
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7, frameon=False)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(title or world.scene.name, fontsize=9)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return path


def render_scene(scene_ref: str, path: Path, scene_dirs: list[str] | None = None, **kwargs) -> Path:
    """Standalone helper: load a scene by reference and draw it."""
    from cogexplore.plugins.env.sim.scene import load_scene
    from cogexplore.plugins.env.sim.world import build_world

    return render_world(build_world(load_scene(scene_ref, scene_dirs)), path, **kwargs)

