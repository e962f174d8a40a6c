"""Hand-built selection contexts for the non-LLM selector tests: a fake map and candidate builders.

Imported by the test modules as `selector_helpers` (pytest puts this directory on sys.path)."""

from __future__ import annotations

import numpy as np

from cogexplore.core.grid import FREE, OCCUPIED, UNKNOWN, Grid2D
from cogexplore.core.interfaces import Mapper, SelectionContext
from cogexplore.core.types import Candidate, CandidateKind, Description, ObjectPoint, Pose, Task


class FakeMapper(Mapper):
    """A height-independent map: a 2D state grid (FREE/OCCUPIED/UNKNOWN) extruded from z=0 to
    ``height``; everything outside the grid or above ``height`` is unknown."""

    def __init__(
        self, size_m: float = 30.0, resolution: float = 0.1, origin=(-15.0, -15.0), height: float = 2.5
    ):
        super().__init__()
        n = round(size_m / resolution)
        self.cells = np.full((n, n), UNKNOWN, dtype=np.int8)
        self.origin = origin
        self.resolution = resolution
        self.height = height
        self.queries = 0

    # painting helpers (world coordinates, inclusive boxes)
    def _slices(self, x0, y0, x1, y1):
        ix0 = int(np.floor((x0 - self.origin[0]) / self.resolution))
        ix1 = int(np.ceil((x1 - self.origin[0]) / self.resolution))
        iy0 = int(np.floor((y0 - self.origin[1]) / self.resolution))
        iy1 = int(np.ceil((y1 - self.origin[1]) / self.resolution))
        return slice(max(iy0, 0), max(iy1, 0)), slice(max(ix0, 0), max(ix1, 0))

    def paint(self, x0, y0, x1, y1, state):
        self.cells[self._slices(x0, y0, x1, y1)] = state
        return self

    def free(self, x0, y0, x1, y1):
        return self.paint(x0, y0, x1, y1, FREE)

    def wall(self, x0, y0, x1, y1):
        return self.paint(x0, y0, x1, y1, OCCUPIED)

    def reset(self) -> None:
        self.cells[:] = UNKNOWN

    def integrate(self, scan) -> None:  # not used by selectors
        pass

    def query(self, points: np.ndarray) -> np.ndarray:
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        self.queries += pts.shape[0]
        grid = self.traversability()
        out = grid.value_at(pts[:, :2]).astype(np.int8)
        out[(pts[:, 2] < 0) | (pts[:, 2] > self.height)] = UNKNOWN
        return out

    def traversability(self) -> Grid2D:
        return Grid2D(cells=self.cells, origin=self.origin, resolution=self.resolution)


ORIGIN = Pose(0.0, 0.0)
TASK = Task(name="we", query="Find the whiteboard eraser", target="whiteboard eraser", scene="school")


def cand(number, kind, x, y, z=0.0, pose=ORIGIN, **kw) -> Candidate:
    """A candidate with its Euclidean distance from ``pose`` filled in."""
    if isinstance(kind, str):
        kind = CandidateKind(kind)
    dist = float(np.hypot(x - pose.x, y - pose.y))
    return Candidate(number=number, kind=kind, xyz=(float(x), float(y), float(z)), distance=dist, **kw)


def make_context(
    candidates,
    mapper=None,
    *,
    task=TASK,
    pose=ORIGIN,
    objects=(),
    visited=None,
    description=None,
    memory=(),
    step=1,
    ground_truth=None,
) -> SelectionContext:
    if mapper is None:
        mapper = FakeMapper().free(-15, -15, 15, 15)
    if visited is None:
        visited = np.array([[pose.x, pose.y, pose.z]])
    if isinstance(description, str):
        description = Description(text=description)
    return SelectionContext(
        task=task,
        step=step,
        time_s=10.0 * step,
        pose=pose,
        candidates=list(candidates),
        objects=list(objects),
        labels=[task.target],
        description=description,
        memory=list(memory),
        interrupt=None,
        mapper=mapper,
        visited=np.asarray(visited, dtype=float).reshape(-1, 3),
        ground_truth=ground_truth,
    )


def target_object(track_id, x, y, confidence, observations=3, label="whiteboard eraser") -> ObjectPoint:
    return ObjectPoint(
        track_id=track_id,
        label=label,
        xyz=np.array([x, y, 0.8]),
        confidence=confidence,
        observations=observations,
    )
