"""The default candidate generator: GBPlanner's random graphs, then the paper's steps on top.

GBPlanner (Dang et al., the ``ntnu-arl/gbplanner_ros`` planner; reimplemented here, parameters from
its ground-robot config, see ``conf/candidates/gbplanner.yaml``) plans on two graphs:

* a dense **local graph**, rebuilt at every decision: a rapidly-exploring random graph grown from
  the robot. Points are drawn uniformly in a box around the robot; a draw that is not on mapped,
  traversable floor is rejected; it is pulled towards its nearest vertex to at most the maximum
  edge length, and joins if the edge to that vertex is collision-free for the robot's footprint;
  then it is also linked to every vertex within the neighbour range whose edge is free;
* a sparse **global graph**, kept across decisions: the robot's positions and local vertices
  farther than ``global_spacing_m`` from every global vertex join it, linked by free edges; it is
  re-checked against the current map at each decision and joined to the local graph.

Edges are checked against the mapper's traversability view, which is inflated by the robot's
radius: an edge is free when every cell it passes through is FREE. Graph vertices whose
volumetric gain (lidar rays cast against the map, :mod:`cogexplore.core.volumetric`) covers at
least ``frontier_percentage_threshold`` of a full view are GBPlanner's frontiers.

On top, the paper's steps (sec. 3.1-3.2): frontier vertices become the frontier points (spread
``frontier_spacing_m`` apart); the other vertices (local ones inside the box, global ones outside)
are graph points, labelled *new* when farther than ``new_threshold_m`` from every graph point of
the previous decision (KD-tree) and thinned by a 2D Gaussian weight on their distance from the
robot; the detector's object tracks complete the list. Each graph and frontier candidate carries
its shortest path through the joined graph (:attr:`Candidate.graph_path`).

With ``full_graph`` (a selector that scores graph paths asks for it through its config; VEFEP does)
nothing is thinned or capped: every reachable vertex is listed.

All random draws come from the plugin's seeded generator: the same seed and the same maps give the
same graphs.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from cogexplore.core.errors import ConfigError
from cogexplore.core.grid import FREE, Grid2D
from cogexplore.core.interfaces import CandidateGenerator, Mapper, PluginContext
from cogexplore.core.types import Candidate, CandidateKind, ObjectPoint, Pose
from cogexplore.core.volumetric import LidarGainConfig, cluster_representatives, is_frontier_view, unknown_samples
from cogexplore.plugins.candidates.common import (
    Point,
    by_distance,
    cap_objects,
    number,
    object_points,
    reachability,
)


@dataclass
class GBPlannerConfig:
    """Settings of the GBPlanner candidate generator (graph parameters after GBPlanner's ground
    robot; see conf/candidates/gbplanner.yaml for the source of each)."""

    # Half side (m) of the square local sampling box around the robot.
    local_half_extent_m: float = 10.0
    # Shortest and longest edge (m) of a new vertex to its nearest vertex.
    edge_length_min_m: float = 0.1
    edge_length_max_m: float = 3.0
    # A new vertex is also linked to vertices within this range (m) ...
    nearest_range_m: float = 2.5
    # ... whose distance lies strictly between these (m).
    nearest_range_min_m: float = 0.1
    nearest_range_max_m: float = 3.0
    # Growth stops at this many vertices or edges, or after this many draws.
    num_vertices_max: int = 500
    num_edges_max: int = 5000
    num_loops_max: int = 20000
    # Give up after this many draws if nothing but the root was added.
    num_loops_cutoff: int = 2000
    # A local vertex joins the global graph when farther than this (m) from every global vertex.
    global_spacing_m: float = 2.0
    # The robot's cell is replaced by the nearest FREE cell within this distance (m) as the root.
    root_snap_m: float = 1.0
    # The robot's lidar, for the volumetric gain that marks frontier vertices.
    lidar: LidarGainConfig = field(default_factory=LidarGainConfig)
    # A vertex is a frontier when its view's unknown share is at least this.
    frontier_percentage_threshold: float = 0.05
    # Vertices within this radius (m) share one gain computation (GBPlanner's clustering).
    gain_cluster_radius_m: float = 0.5
    # List every reachable vertex, unthinned and uncapped (for selectors that score graph paths).
    full_graph: bool = False
    # --- the paper's steps on top ---
    # Frontier points are frontier vertices at least this far (m) apart, the best gain first.
    frontier_spacing_m: float = 2.0
    # Standard deviation (m) of the 2D Gaussian weight on a graph point's distance from the robot.
    sigma_m: float = 6.0
    # Keep probability far from the robot (the Gaussian's floor), so distant areas stay represented.
    min_keep_prob: float = 0.12
    # Graph points closer than this (m) to the robot are not offered.
    min_distance_m: float = 0.75
    # A graph point farther than this (m) from every graph point of the previous decision is "new".
    new_threshold_m: float = 3.0
    # New points skip the thinning and fill up to half of max_graph_points first.
    keep_new: bool = True
    # An object is offered only if a reachable cell lies within this distance (m) of its centroid.
    object_snap_radius_m: float = 1.5
    # Caps per kind and in total; the list is ordered objects, frontiers, graph points.
    max_objects: int = 8
    max_frontiers: int = 12
    max_graph_points: int = 20
    max_candidates: int = 40


@dataclass
class Graph:
    """Vertices (N, 2) world xy and undirected edges (E, 2) vertex indices with lengths (E,)."""

    xy: np.ndarray
    edges: np.ndarray
    lengths: np.ndarray

    @staticmethod
    def empty() -> "Graph":
        return Graph(np.zeros((0, 2)), np.zeros((0, 2), np.int64), np.zeros(0))


def segments_free(grid: Grid2D, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(E,) whether each segment a→b stays on FREE cells (conservatively: samples every half cell,
    and between two samples in diagonal cells both side cells too, so no cell the segment touches
    is missed)."""
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    e = a.shape[0]
    if e == 0:
        return np.zeros(0, dtype=bool)
    res = grid.resolution
    d = b - a
    length = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2)
    n = int(math.ceil(float(length.max()) / (0.5 * res))) + 1
    t = np.minimum(np.arange(n + 1)[None, :] * (0.5 * res) / np.maximum(length, 1e-12)[:, None], 1.0)
    ix = np.floor((a[:, 0, None] + t * d[:, 0, None] - grid.origin[0]) / res).astype(np.int64)
    iy = np.floor((a[:, 1, None] + t * d[:, 1, None] - grid.origin[1]) / res).astype(np.int64)
    cells = grid.cells
    h, w = cells.shape
    ys = np.concatenate([iy, iy[:, 1:]], axis=1)
    xs = np.concatenate([ix, ix[:, :-1]], axis=1)
    ys2, xs2 = iy[:, :-1], ix[:, 1:]
    ys, xs = np.concatenate([ys, ys2], axis=1), np.concatenate([xs, xs2], axis=1)
    inside = (ys >= 0) & (ys < h) & (xs >= 0) & (xs < w)
    free = np.zeros(ys.shape, dtype=bool)
    free[inside] = cells[ys[inside], xs[inside]] == FREE
    return free.all(axis=1)


def points_free(grid: Grid2D, xy: np.ndarray) -> np.ndarray:
    """(N,) whether each point lies on a FREE cell (outside the grid: not)."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    ix = np.floor((xy[:, 0] - grid.origin[0]) / grid.resolution).astype(np.int64)
    iy = np.floor((xy[:, 1] - grid.origin[1]) / grid.resolution).astype(np.int64)
    h, w = grid.cells.shape
    inside = (iy >= 0) & (iy < h) & (ix >= 0) & (ix < w)
    out = np.zeros(xy.shape[0], dtype=bool)
    out[inside] = grid.cells[iy[inside], ix[inside]] == FREE
    return out


class GBPlannerCandidates(CandidateGenerator):
    """GBPlanner's local random graph + sparse global graph, frontier vertices by volumetric gain,
    then the paper's "new" labels, Gaussian thinning and object points."""

    Config = GBPlannerConfig

    def __init__(self, config: GBPlannerConfig | None = None, context: PluginContext | None = None) -> None:
        super().__init__(config, context)
        cfg = self.config
        for name in (
            "local_half_extent_m",
            "edge_length_max_m",
            "nearest_range_m",
            "global_spacing_m",
            "sigma_m",
            "gain_cluster_radius_m",
        ):
            if not getattr(cfg, name) > 0:
                raise ConfigError(f"candidates=gbplanner: {name} must be > 0 (got {getattr(cfg, name)})")
        if not 0 <= cfg.edge_length_min_m < cfg.edge_length_max_m:
            raise ConfigError("candidates=gbplanner: need 0 <= edge_length_min_m < edge_length_max_m")
        if cfg.num_vertices_max < 2 or cfg.num_loops_max < 1:
            raise ConfigError("candidates=gbplanner: num_vertices_max must be >= 2 and num_loops_max >= 1")
        if not 0.0 <= cfg.min_keep_prob <= 1.0:
            raise ConfigError(f"candidates=gbplanner: min_keep_prob must lie in [0, 1] (got {cfg.min_keep_prob})")
        try:
            self.gain_model = cfg.lidar.model()
            self.gain_model.validate("candidates=gbplanner: lidar")
        except ValueError as e:
            raise ConfigError(str(e)) from None
        self.reset()

    def reset(self) -> None:
        self._rng = self.rng("graph")
        self._thin_rng = self.rng("thinning")
        #: The sparse global graph, kept across decisions.
        self.global_graph = Graph.empty()
        #: The latest local graph (vertex 0 is the root).
        self.local_graph = Graph.empty()
        #: Graph points (before thinning) of the latest call, world xy (N, 2), for the "new" label.
        self.graph_points: np.ndarray | None = None

    # -- the local random graph -------------------------------------------------------------------
    def build_local(self, grid: Grid2D, root: np.ndarray) -> Graph:
        """GBPlanner's rapidly-exploring random graph grown from ``root`` in the local box."""
        cfg = self.config
        cap_v = cfg.num_vertices_max
        xy = np.zeros((cap_v, 2))
        xy[0] = root
        n = 1
        edges: list[tuple[int, int, float]] = []
        lo = root - cfg.local_half_extent_m
        hi = root + cfg.local_half_extent_m
        loops = 0
        batch = 256
        while loops < cfg.num_loops_max and n < cap_v and len(edges) < cfg.num_edges_max:
            draws = self._rng.uniform(lo, hi, size=(batch, 2))
            free = points_free(grid, draws)
            for k in range(batch):
                if loops >= cfg.num_loops_max or n >= cap_v or len(edges) >= cfg.num_edges_max:
                    break
                loops += 1
                if loops >= cfg.num_loops_cutoff and n <= 1:
                    loops = cfg.num_loops_max
                    break
                if not free[k]:
                    continue
                diff = draws[k] - xy[:n]
                d2 = np.einsum("ij,ij->i", diff, diff)
                near = int(np.argmin(d2))
                dist = math.sqrt(float(d2[near]))
                if dist <= cfg.edge_length_min_m:
                    continue
                new = draws[k]
                if dist > cfg.edge_length_max_m:
                    new = xy[near] + (draws[k] - xy[near]) * (cfg.edge_length_max_m / dist)
                    dist = cfg.edge_length_max_m
                    if not points_free(grid, new)[0]:
                        continue
                dn = np.sqrt(np.einsum("ij,ij->i", xy[:n] - new, xy[:n] - new))
                cand = np.flatnonzero(
                    (dn <= cfg.nearest_range_m) & (dn > cfg.nearest_range_min_m) & (dn < cfg.nearest_range_max_m)
                )
                cand = cand[cand != near]
                # The edge to the nearest vertex (which decides) and those to the neighbours in one
                # check; each segment's samples do not depend on the others'.
                ok = segments_free(
                    grid, np.vstack([xy[near][None], np.repeat(new[None], cand.size, axis=0)]),
                    np.vstack([new[None], xy[cand]]),
                )
                if not ok[0]:
                    continue
                xy[n] = new
                edges.append((n, near, dist))
                edges.extend((n, int(j), float(dn[j])) for j in cand[ok[1:]])
                n += 1
        e = np.array([(i, j) for i, j, _ in edges], dtype=np.int64).reshape(-1, 2)
        lengths = np.array([w for _, _, w in edges], dtype=float)
        return Graph(xy[:n].copy(), e, lengths)

    # -- the sparse global graph ------------------------------------------------------------------
    def update_global(self, grid: Grid2D, local: Graph, local_dist: np.ndarray) -> None:
        """Re-check the global graph against the map, then let far-apart local vertices join it."""
        cfg = self.config
        g = self.global_graph
        if g.xy.shape[0]:
            keep_v = points_free(grid, g.xy)
            ok_e = keep_v[g.edges[:, 0]] & keep_v[g.edges[:, 1]] if g.edges.size else np.zeros(0, bool)
            if ok_e.any():
                ok_e[ok_e] = segments_free(grid, g.xy[g.edges[ok_e, 0]], g.xy[g.edges[ok_e, 1]])
            remap = np.cumsum(keep_v) - 1
            g = Graph(g.xy[keep_v], remap[g.edges[ok_e]].reshape(-1, 2), g.lengths[ok_e])
        xy = list(g.xy)
        edges = [tuple(e) for e in g.edges.tolist()]
        lengths = list(g.lengths)
        order = np.argsort(local_dist, kind="stable")
        for v in order:
            if not np.isfinite(local_dist[v]):
                continue
            p = local.xy[v]
            if xy:
                arr = np.asarray(xy)
                d = np.hypot(arr[:, 0] - p[0], arr[:, 1] - p[1])
                if d.min() < cfg.global_spacing_m:
                    continue
                near = np.flatnonzero(d < cfg.nearest_range_max_m + cfg.global_spacing_m)
                ok = segments_free(grid, np.repeat(p[None], near.size, axis=0), arr[near]) if near.size else near
                links = near[ok] if near.size else near
            else:
                links = np.zeros(0, np.int64)
                d = np.zeros(0)
            idx = len(xy)
            xy.append(p.copy())
            for j in links:
                edges.append((idx, int(j)))
                lengths.append(float(d[j]))
        self.global_graph = Graph(
            np.asarray(xy, dtype=float).reshape(-1, 2),
            np.asarray(edges, dtype=np.int64).reshape(-1, 2),
            np.asarray(lengths, dtype=float),
        )

    def joined(self, grid: Grid2D, local: Graph) -> tuple[Graph, int]:
        """The local graph (vertices first) plus the global graph, linked where free; returns it and
        the number of local vertices."""
        cfg = self.config
        g = self.global_graph
        nl = local.xy.shape[0]
        xy = np.vstack([local.xy, g.xy])
        edges = [local.edges, g.edges + nl]
        lengths = [local.lengths, g.lengths]
        if g.xy.shape[0] and nl:
            tree = cKDTree(local.xy)
            pairs = tree.query_ball_point(g.xy, r=cfg.nearest_range_max_m)
            gi = np.array([i for i, js in enumerate(pairs) for _ in js], dtype=np.int64)
            li = np.array([j for js in pairs for j in js], dtype=np.int64)
            if gi.size:
                ok = segments_free(grid, g.xy[gi], local.xy[li])
                gi, li = gi[ok], li[ok]
                edges.append(np.stack([li, gi + nl], axis=1))
                lengths.append(np.hypot(*(local.xy[li] - g.xy[gi]).T))
        return Graph(xy, np.concatenate(edges).reshape(-1, 2), np.concatenate(lengths)), nl

    # -- one decision -------------------------------------------------------------------------------
    def _root(self, grid: Grid2D, pose: Pose) -> np.ndarray:
        here = pose.xy
        if points_free(grid, here)[0]:
            return here
        r = int(math.ceil(self.config.root_snap_m / grid.resolution))
        iy, ix = grid.world_to_index(here)
        yy, xx = np.mgrid[int(iy) - r : int(iy) + r + 1, int(ix) - r : int(ix) + r + 1]
        c = grid.index_to_world(yy, xx).reshape(-1, 2)
        free = points_free(grid, c)
        if not free.any():
            return here
        c = c[free]
        return c[np.argmin(np.hypot(c[:, 0] - here[0], c[:, 1] - here[1]))]

    def generate(self, pose: Pose, mapper: Mapper, objects: list[ObjectPoint]) -> list[Candidate]:
        cfg = self.config
        grid = mapper.traversability()
        root = self._root(grid, pose)
        local = self.build_local(grid, root)
        self.local_graph = local
        local_dist = _distances(local, 0)
        self.update_global(grid, local, local_dist)
        graph, nl = self.joined(grid, local)
        dist, pred = dijkstra(_matrix(graph), directed=False, indices=0, return_predecessors=True)

        # Offered vertices: local ones (the box) and global ones outside the box.
        half = cfg.local_half_extent_m
        inside = np.all(np.abs(graph.xy - root) <= half, axis=1)
        offer = np.isfinite(dist) & ((np.arange(graph.xy.shape[0]) < nl) | ~inside)
        offer[0] = False
        d_robot = np.hypot(graph.xy[:, 0] - pose.x, graph.xy[:, 1] - pose.y)
        offer &= d_robot >= (0.0 if cfg.full_graph else cfg.min_distance_m)
        idx = np.flatnonzero(offer)
        # Leaves of the shortest-path tree take their gain first (GBPlanner's clustering order).
        leaf = np.ones(graph.xy.shape[0], dtype=bool)
        leaf[pred[pred >= 0]] = False
        unknown = self._gains(mapper, graph.xy[idx], leaf[idx])
        frontier = is_frontier_view(unknown, self.gain_model, cfg.frontier_percentage_threshold)

        def path_of(v: int) -> tuple[tuple[float, float, float], ...]:
            chain = [v]
            while pred[chain[-1]] >= 0:
                chain.append(int(pred[chain[-1]]))
            pts = [(float(pose.x), float(pose.y), 0.0)]
            pts += [(float(graph.xy[u, 0]), float(graph.xy[u, 1]), 0.0) for u in reversed(chain)]
            if len(pts) > 1 and math.dist(pts[0], pts[1]) < 1e-9:
                pts.pop(0)
            return tuple(pts)

        def point(kind: CandidateKind, v: int, new: bool = False) -> Point:
            return Point(
                kind,
                (float(graph.xy[v, 0]), float(graph.xy[v, 1]), 0.0),
                    pose.distance_to((graph.xy[v, 0], graph.xy[v, 1], 0.0)),
                float(dist[v] + np.hypot(*(root - pose.xy))),
                new=new,
            )

        tree, _ = reachability(grid, pose)
        objs = cap_objects(object_points(objects, pose, tree, cfg.object_snap_radius_m, True), cfg.max_objects)

        f_idx, g_idx = idx[frontier], idx[~frontier]
        if not cfg.full_graph:
            f_idx = self._spread(graph.xy, f_idx, unknown[frontier])
        fronts = by_distance([point(CandidateKind.FRONTIER, int(v)) for v in f_idx])
        if not cfg.full_graph:
            fronts = fronts[: max(0, cfg.max_frontiers)]

        xy = graph.xy[g_idx]
        previous, self.graph_points = self.graph_points, xy
        if previous is None or previous.shape[0] == 0:
            new = np.ones(xy.shape[0], dtype=bool)
            exempt = np.zeros(xy.shape[0], dtype=bool)
        else:
            nearest, _ = cKDTree(previous).query(xy, k=1) if xy.shape[0] else (np.zeros(0), None)
            new = nearest > cfg.new_threshold_m
            exempt = new if cfg.keep_new else np.zeros_like(new)
        if cfg.full_graph:
            chosen = np.arange(xy.shape[0])
        else:
            d = d_robot[g_idx]
            weight = cfg.min_keep_prob + (1.0 - cfg.min_keep_prob) * np.exp(-0.5 * (d / cfg.sigma_m) ** 2)
            keep = (self._thin_rng.random(xy.shape[0]) < weight) | exempt
            chosen = self._cap(np.flatnonzero(keep), exempt)
        graph_pts = by_distance([point(CandidateKind.GRAPH, int(g_idx[k]), bool(new[k])) for k in chosen])

        pts = objs + fronts + graph_pts
        if not cfg.full_graph:
            pts = pts[: max(0, cfg.max_candidates)]
        vertex_of = {(float(graph.xy[v, 0]), float(graph.xy[v, 1]), 0.0): k for k, v in enumerate(idx)}
        out = []
        for c in number(pts):
            k = vertex_of.get(c.xyz) if c.kind != CandidateKind.OBJECT else None
            if k is None:
                out.append(c)
            else:
                out.append(_with_path(c, path_of(int(idx[k])), (self.gain_model, float(unknown[k]))))
        return out

    def _gains(self, mapper: Mapper, xy: np.ndarray, leaf: np.ndarray) -> np.ndarray:
        """Unknown samples seen from each vertex, cast from GBPlanner's cluster representatives
        (leaves first; a vertex within ``gain_cluster_radius_m`` of one takes its gain)."""
        if xy.shape[0] == 0:
            return np.zeros(0)
        rep = cluster_representatives(xy, self.config.gain_cluster_radius_m, leaf)
        heads, inv = np.unique(rep, return_inverse=True)
        centres = np.hstack([xy[heads], np.zeros((heads.size, 1))])
        return unknown_samples(mapper, centres, self.gain_model)[inv.ravel()]

    def _spread(self, xy: np.ndarray, idx: np.ndarray, gain: np.ndarray) -> np.ndarray:
        """Frontier vertices at least ``frontier_spacing_m`` apart, the highest gain first."""
        order = np.lexsort((idx, -gain))
        taken: list[int] = []
        for k in order:
            p = xy[idx[k]]
            if all(math.dist(p, xy[t]) >= self.config.frontier_spacing_m for t in taken):
                taken.append(int(idx[k]))
        return np.asarray(taken, dtype=np.int64)

    def _cap(self, idx: np.ndarray, first: np.ndarray) -> np.ndarray:
        """At most ``max_graph_points`` kept points, a uniform draw, new ones (with ``keep_new``)
        filling up to half of the cap first."""
        cap = max(0, self.config.max_graph_points)
        if idx.size <= cap:
            return idx
        chosen = np.empty(0, dtype=idx.dtype)
        fresh = idx[first[idx]]
        take = min(fresh.size, cap // 2)
        if take:
            chosen = self._thin_rng.choice(fresh, size=take, replace=False)
        rest = np.setdiff1d(idx, chosen)
        more = self._thin_rng.choice(rest, size=cap - chosen.size, replace=False)
        return np.sort(np.concatenate([chosen, more]))


def _matrix(graph: Graph):
    n = graph.xy.shape[0]
    # One entry per vertex pair (a sparse matrix would add up duplicates); both directions.
    e = np.sort(graph.edges, axis=1)
    _, first = np.unique(e, axis=0, return_index=True)
    e, w = e[first], np.maximum(graph.lengths[first], 1e-9)
    rows, cols = np.concatenate([e[:, 0], e[:, 1]]), np.concatenate([e[:, 1], e[:, 0]])
    return coo_matrix((np.concatenate([w, w]), (rows, cols)), shape=(n, n)).tocsr()


def _distances(graph: Graph, source: int) -> np.ndarray:
    if graph.xy.shape[0] == 0:
        return np.zeros(0)
    return dijkstra(_matrix(graph), directed=False, indices=source)


def _with_path(c: Candidate, path: tuple[tuple[float, float, float], ...], gain: tuple) -> Candidate:
    return dataclasses.replace(c, graph_path=path, view_gain=gain)
