"""Motion behaviours of the simulated robot: random exploration, planned motion, stop.

These are the behaviours plugin's motion modes when running in simulation
(:class:`~smartloc.sources.MotionCommand` ``random | planned | stop``):

- :class:`Wander` — collision-avoiding random exploration driven by the latest range readings:
  drive ahead with a slowly drifting random curvature, slow down near obstacles, turn in place
  towards the more open side when something is close ahead [G parameters].
- :class:`GridPlanner` — shortest paths on the occupancy grid inflated by the robot's radius
  plus a margin, by Dijkstra (scipy's compiled ``csgraph``) or A* (octile heuristic); paths are
  8-connected cell chains simplified by line-of-sight on the inflated grid.
- :class:`PurePursuit` — tracks a path with a look-ahead point (curvature ``2 sin α / L``),
  turning in place when the path is behind.
- :class:`MotionController` — picks the behaviour for the current mode and turns it into wheel
  commands ``(v, ω)``.
"""

from __future__ import annotations

import heapq
import itertools
import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from smartloc.maps.grid import OccupancyGrid
from smartloc.sources import MotionMode

__all__ = [
    "GridPlanner",
    "MotionController",
    "MotionOptions",
    "PurePursuit",
    "Wander",
    "free_run",
]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

_SQRT2 = math.sqrt(2.0)
_NEIGHBOURS = ((0, 1, 1.0), (1, 0, 1.0), (0, -1, 1.0), (-1, 0, 1.0),
               (1, 1, _SQRT2), (1, -1, _SQRT2), (-1, 1, _SQRT2), (-1, -1, _SQRT2))  # fmt: skip


class MotionOptions(BaseModel):
    """Speeds and tuning of the motion behaviours (all [G] defaults)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    max_speed_mps: float = Field(0.5, gt=0, description="Cruise speed, m/s.")
    max_turn_rate_dps: float = Field(60.0, gt=0, description="Largest turn rate, degrees/s.")
    stop_distance_m: float = Field(
        0.55, gt=0, description="Obstacle ahead closer than this (from the robot): turn in place."
    )
    slow_distance_m: float = Field(1.5, gt=0, description="Start slowing down at this range, m.")
    front_half_angle_deg: float = Field(35.0, gt=0, description="Half width of 'ahead', deg.")
    wander_turn_noise_dps: float = Field(
        25.0, ge=0, description="Random curvature drift of exploration, deg/s per sqrt(s)."
    )
    planner: Literal["dijkstra", "astar"] = Field("dijkstra", description="Path search.")
    plan_resolution_m: float = Field(0.1, gt=0, description="Planning grid cell, metres.")
    inflation_margin_m: float = Field(0.2, ge=0, description="Extra clearance beyond the radius.")
    lookahead_m: float = Field(0.6, gt=0, description="Pure-pursuit look-ahead distance, m.")
    goal_tolerance_m: float = Field(0.3, gt=0, description="A goal counts as reached within, m.")


# --------------------------------------------------------------------------- wander


def free_run(angles: FloatArray, ranges: FloatArray, robot_radius: float) -> float:
    """How far the robot's body can drive straight ahead before touching a reading, metres.

    Every reading whose lateral offset is within the body's half width (plus 5 cm) blocks the
    swept corridor at its forward distance, so an obstacle diagonally ahead counts as well as
    one dead ahead.

    Args:
        angles: ``(B,)`` reading angles in the robot frame, radians.
        ranges: ``(B,)`` ranges from the robot's centre, metres (inf/NaN: no return).
        robot_radius: Body radius, metres.

    Returns:
        The free run (negative when something already touches the front), or ``inf``.
    """
    r = np.where(np.isfinite(ranges), ranges, np.inf)
    forward = r * np.cos(angles)
    lateral = np.abs(r * np.sin(angles))
    blocking = (lateral < robot_radius + 0.05) & (forward > -0.05) & np.isfinite(r)
    if not blocking.any():
        return math.inf
    half = np.sqrt(np.maximum((robot_radius + 0.05) ** 2 - lateral[blocking] ** 2, 0.0))
    return float((forward[blocking] - half).min())


@dataclass
class Wander:
    """Collision-avoiding random exploration from range readings.

    Attributes:
        options: Speeds and distances.
        rng: The generator of the random curvature.
        robot_radius: Robot radius, metres (ranges are from the sensor at the centre).
    """

    options: MotionOptions
    rng: np.random.Generator
    robot_radius: float
    _omega: float = 0.0
    _turning: int = 0
    _seen: tuple[object, tuple[float, float, float]] | None = None

    def _summary(self, angles: FloatArray, ranges: FloatArray) -> tuple[float, float, float]:
        """``(clearance ahead, openness left, openness right)``, computed once per scan."""
        if self._seen is not None and self._seen[0] is ranges:
            return self._seen[1]
        o = self.options
        r = np.where(np.isfinite(ranges), ranges, np.inf)
        front = np.abs(angles) <= math.radians(o.front_half_angle_deg)
        d_front = float(r[front].min()) if front.any() else math.inf
        clearance = min(d_front - self.robot_radius, free_run(angles, ranges, self.robot_radius))
        left = r[(angles > 0) & (angles < math.pi / 2)]
        right = r[(angles < 0) & (angles > -math.pi / 2)]
        open_left = float(np.minimum(left, 5.0).mean()) if left.size else 0.0
        open_right = float(np.minimum(right, 5.0).mean()) if right.size else 0.0
        self._seen = (ranges, (clearance, open_left, open_right))
        return clearance, open_left, open_right

    def velocity(self, angles: FloatArray, ranges: FloatArray, dt: float) -> tuple[float, float]:
        """Wheel command from the latest ranges.

        Args:
            angles: ``(B,)`` beam angles in the robot frame, radians.
            ranges: ``(B,)`` measured ranges, metres (max range or NaN for no return).
            dt: Time until the next command, seconds.

        Returns:
            ``(v, ω)`` in m/s and rad/s.
        """
        o = self.options
        w_max = math.radians(o.max_turn_rate_dps)
        clearance, open_left, open_right = self._summary(angles, ranges)
        if self._turning:
            if clearance > o.stop_distance_m * 1.6:
                self._turning = 0
            else:
                return 0.0, self._turning * w_max
        if clearance < o.stop_distance_m:
            self._turning = 1 if open_left >= open_right else -1
            self._omega = 0.0
            return 0.0, self._turning * w_max
        noise = math.radians(o.wander_turn_noise_dps) * math.sqrt(max(dt, 0.0))
        self._omega = 0.9 * self._omega + float(self.rng.normal(0.0, noise))
        self._omega = max(-0.5 * w_max, min(0.5 * w_max, self._omega))
        span = max(o.slow_distance_m - o.stop_distance_m, 1e-6)
        v = o.max_speed_mps * min(1.0, (clearance - o.stop_distance_m) / span)
        # steer away from the nearer side
        bias = 0.6 * w_max * (open_left - open_right) / max(open_left + open_right, 1e-6)
        return max(v, 0.0), max(-w_max, min(w_max, self._omega + bias))


# --------------------------------------------------------------------------- planner


@dataclass(frozen=True, eq=False)
class GridPlanner:
    """Shortest paths on an inflated occupancy grid.

    Attributes:
        blocked: ``(H, W)`` cells the robot's centre may not enter.
        resolution: Planning cell size, metres.
        origin: ``(x, y)`` of the lower-left corner of cell ``(0, 0)``.
    """

    blocked: BoolArray
    resolution: float
    origin: tuple[float, float]
    _graph: csr_matrix = field(repr=False)
    _sight: BoolArray = field(repr=False)

    @classmethod
    def from_grid(
        cls,
        grid: OccupancyGrid,
        robot_radius: float,
        *,
        margin: float = 0.2,
        resolution: float = 0.1,
        sight_margin: float = 0.25,
    ) -> GridPlanner:
        """Inflate a map and build the planning graph.

        Args:
            grid: The map (unknown cells count as blocked); its origin must not be rotated.
            robot_radius: Robot radius, metres.
            margin: Extra clearance, metres.
            resolution: Planning cell size, metres (rounded to a multiple of the map's).
            sight_margin: Extra clearance a straight shortcut of the cell path must keep.

        Returns:
            The planner.
        """
        if abs(grid.origin.theta) > 1e-12:
            raise ValueError("the planner needs an axis-aligned grid (origin theta = 0)")
        factor = max(1, round(resolution / grid.resolution))
        blocked_fine = grid.blocked(unknown_is_occupied=True)
        h, w = blocked_fine.shape
        hc, wc = -(-h // factor), -(-w // factor)
        padded = np.ones((hc * factor, wc * factor), dtype=bool)
        padded[:h, :w] = blocked_fine
        coarse = padded.reshape(hc, factor, wc, factor).any(axis=(1, 3))
        res = grid.resolution * factor
        dist = ndimage.distance_transform_edt(~coarse) * res
        blocked = dist <= robot_radius + margin
        return cls(
            blocked=blocked,
            resolution=res,
            origin=(grid.origin.x, grid.origin.y),
            _graph=_grid_graph(blocked, res),
            # shortcuts of the cell chain keep a wider berth, so path tracking that cuts
            # corners still clears the obstacles; narrow passages keep the plain chain
            _sight=dist <= robot_radius + margin + sight_margin,
        )

    def cell_of(self, xy: tuple[float, float]) -> tuple[int, int]:
        """``(row, col)`` of a world point."""
        return (
            math.floor((xy[1] - self.origin[1]) / self.resolution),
            math.floor((xy[0] - self.origin[0]) / self.resolution),
        )

    def centre_of(self, rc: tuple[int, int]) -> tuple[float, float]:
        """World ``(x, y)`` of a cell centre."""
        return (
            self.origin[0] + (rc[1] + 0.5) * self.resolution,
            self.origin[1] + (rc[0] + 0.5) * self.resolution,
        )

    def _free_near(self, rc: tuple[int, int], radius_cells: int = 8) -> tuple[int, int] | None:
        h, w = self.blocked.shape
        r0, c0 = rc
        best: tuple[float, tuple[int, int]] | None = None
        for r in range(max(r0 - radius_cells, 0), min(r0 + radius_cells + 1, h)):
            for c in range(max(c0 - radius_cells, 0), min(c0 + radius_cells + 1, w)):
                if not self.blocked[r, c]:
                    d = (r - r0) ** 2 + (c - c0) ** 2
                    if best is None or d < best[0]:
                        best = (d, (r, c))
        return None if best is None else best[1]

    def distance_field(self, goal_xy: tuple[float, float]) -> FloatArray:
        """``(H, W)`` path length to the goal from every cell (inf where unreachable), metres."""
        goal = self._free_near(self.cell_of(goal_xy))
        if goal is None:
            return np.full(self.blocked.shape, np.inf)
        w = self.blocked.shape[1]
        dist = dijkstra(self._graph, directed=False, indices=goal[0] * w + goal[1])
        return np.asarray(dist, dtype=np.float64).reshape(self.blocked.shape)

    def plan(
        self, start_xy: tuple[float, float], goal_xy: tuple[float, float], method: str = "dijkstra"
    ) -> FloatArray | None:
        """A collision-free path from start to goal.

        Args:
            start_xy: Start point, metres.
            goal_xy: Goal point, metres.
            method: ``dijkstra`` or ``astar`` (same path length; A* expands fewer cells).

        Returns:
            ``(K, 2)`` waypoints from start to goal, or ``None`` when the goal is unreachable.
        """
        start = self._free_near(self.cell_of(start_xy))
        goal = self._free_near(self.cell_of(goal_xy))
        if start is None or goal is None:
            return None
        if method == "astar":
            cells = self._astar(start, goal)
        elif method == "dijkstra":
            cells = self._dijkstra(start, goal)
        else:
            raise ValueError(f"unknown planner {method!r}; use dijkstra or astar")
        if cells is None:
            return None
        pts = [start_xy] + [self.centre_of(c) for c in self._simplify(cells)[1:-1]] + [goal_xy]
        return np.asarray(pts, dtype=np.float64)

    def path_length(self, cells: list[tuple[int, int]]) -> float:
        """Length of an 8-connected cell chain, metres."""
        total = 0.0
        for (r0, c0), (r1, c1) in itertools.pairwise(cells):
            total += math.hypot(r1 - r0, c1 - c0)
        return total * self.resolution

    def _dijkstra(
        self, start: tuple[int, int], goal: tuple[int, int]
    ) -> list[tuple[int, int]] | None:
        w = self.blocked.shape[1]
        s, g = start[0] * w + start[1], goal[0] * w + goal[1]
        dist, pred = dijkstra(
            self._graph, directed=False, indices=s, return_predecessors=True, limit=np.inf
        )
        if not np.isfinite(dist[g]):
            return None
        chain = [g]
        while chain[-1] != s:
            chain.append(int(pred[chain[-1]]))
        return [(k // w, k % w) for k in reversed(chain)]

    def _astar(self, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]] | None:
        h, w = self.blocked.shape
        blocked = self.blocked

        def heuristic(r: int, c: int) -> float:
            dr, dc = abs(r - goal[0]), abs(c - goal[1])
            return (dr + dc) + (_SQRT2 - 2.0) * min(dr, dc)

        g_cost = {start: 0.0}
        parent: dict[tuple[int, int], tuple[int, int]] = {}
        heap = [(heuristic(*start), 0.0, start)]
        closed: set[tuple[int, int]] = set()
        while heap:
            _f, g, cur = heapq.heappop(heap)
            if cur in closed:
                continue
            if cur == goal:
                chain = [cur]
                while chain[-1] != start:
                    chain.append(parent[chain[-1]])
                return list(reversed(chain))
            closed.add(cur)
            r, c = cur
            for dr, dc, cost in _NEIGHBOURS:
                nr, nc = r + dr, c + dc
                if not (0 <= nr < h and 0 <= nc < w) or blocked[nr, nc]:
                    continue
                if dr and dc and (blocked[r + dr, c] or blocked[r, c + dc]):
                    continue
                ng = g + cost
                nxt = (nr, nc)
                if ng < g_cost.get(nxt, math.inf) - 1e-12:
                    g_cost[nxt] = ng
                    parent[nxt] = cur
                    heapq.heappush(heap, (ng + heuristic(nr, nc), ng, nxt))
        return None

    def _line_free(self, a: tuple[int, int], b: tuple[int, int]) -> bool:
        n = int(max(abs(b[0] - a[0]), abs(b[1] - a[1])) * 2) + 1
        rr = np.rint(np.linspace(a[0], b[0], n + 1)).astype(int)
        cc = np.rint(np.linspace(a[1], b[1], n + 1)).astype(int)
        return not bool(self._sight[rr, cc].any())

    def _simplify(self, cells: list[tuple[int, int]]) -> list[tuple[int, int]]:
        out = [cells[0]]
        i = 0
        while i < len(cells) - 1:
            j = len(cells) - 1
            while j > i + 1 and not self._line_free(cells[i], cells[j]):
                j -= 1
            out.append(cells[j])
            i = j
        return out


def _grid_graph(blocked: BoolArray, res: float) -> csr_matrix:
    h, w = blocked.shape
    idx = np.arange(h * w).reshape(h, w)
    rows: list[npt.NDArray[np.int64]] = []
    cols: list[npt.NDArray[np.int64]] = []
    weights: list[FloatArray] = []
    free = ~blocked
    for dr, dc, cost in _NEIGHBOURS[:2] + _NEIGHBOURS[4:6]:
        # each undirected edge once: offsets (0,1), (1,0), (1,1), (1,-1)
        r0, r1 = 0, h - dr
        c0, c1 = max(0, -dc), w - max(0, dc)
        a = free[r0:r1, c0:c1]
        b = free[r0 + dr : r1 + dr, c0 + dc : c1 + dc]
        ok = a & b
        if dr and dc:
            # no corner cutting: both side cells must be free
            ok &= free[r0 + dr : r1 + dr, c0:c1] & free[r0:r1, c0 + dc : c1 + dc]
        rows.append(idx[r0:r1, c0:c1][ok])
        cols.append(idx[r0 + dr : r1 + dr, c0 + dc : c1 + dc][ok])
        weights.append(np.full(int(ok.sum()), cost * res))
    return csr_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
        shape=(h * w, h * w),
    )


# --------------------------------------------------------------------------- pure pursuit


@dataclass
class PurePursuit:
    """Follows a path by steering towards a look-ahead point.

    Attributes:
        path: ``(K, 2)`` waypoints, metres.
        options: Speeds, look-ahead and goal tolerance.
    """

    path: FloatArray
    options: MotionOptions
    _index: int = 0

    @property
    def goal(self) -> tuple[float, float]:
        """The path's last point."""
        return (float(self.path[-1, 0]), float(self.path[-1, 1]))

    def done(self, pose: tuple[float, float, float]) -> bool:
        """Whether the robot is within the goal tolerance of the path's end."""
        gx, gy = self.goal
        return math.hypot(pose[0] - gx, pose[1] - gy) <= self.options.goal_tolerance_m

    def _lookahead_point(self, x: float, y: float) -> FloatArray:
        p = self.path
        # progress: the segment (from the current one on) closest to the robot
        a, b = p[self._index : -1], p[self._index + 1 :]
        if len(a):
            d = b - a
            dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-12)
            t = np.clip(((x - a[:, 0]) * d[:, 0] + (y - a[:, 1]) * d[:, 1]) / dd, 0.0, 1.0)
            gap = np.hypot(a[:, 0] + t * d[:, 0] - x, a[:, 1] + t * d[:, 1] - y)
            self._index += int(np.argmin(gap))
        la = self.options.lookahead_m
        for k in range(self._index, len(p) - 1):
            a, b = p[k], p[k + 1]
            # farthest intersection of the circle of radius la with segment a-b
            d_ab = b - a
            f = a - np.array([x, y])
            aa = float(d_ab @ d_ab)
            if aa < 1e-12:
                continue
            bb = 2.0 * float(f @ d_ab)
            cc = float(f @ f) - la * la
            disc = bb * bb - 4 * aa * cc
            if disc < 0:
                continue
            t = (-bb + math.sqrt(disc)) / (2 * aa)
            if 0.0 <= t <= 1.0:
                return np.asarray(a + t * d_ab, dtype=np.float64)
        return np.asarray(p[-1], dtype=np.float64)

    def velocity(self, pose: tuple[float, float, float]) -> tuple[float, float]:
        """``(v, ω)`` towards the look-ahead point from ``pose`` (metres, radians)."""
        o = self.options
        w_max = math.radians(o.max_turn_rate_dps)
        x, y, th = pose
        target = self._lookahead_point(x, y)
        dx, dy = float(target[0] - x), float(target[1] - y)
        alpha = math.atan2(dy, dx) - th
        alpha = (alpha + math.pi) % (2 * math.pi) - math.pi
        dist_goal = math.hypot(self.goal[0] - x, self.goal[1] - y)
        if abs(alpha) > math.radians(60.0):
            return 0.0, math.copysign(w_max, alpha)
        v = min(o.max_speed_mps, max(0.1, dist_goal))
        lookahead = max(math.hypot(dx, dy), 1e-6)
        omega = v * 2.0 * math.sin(alpha) / lookahead
        if abs(omega) > w_max:
            v *= w_max / abs(omega)
            omega = math.copysign(w_max, omega)
        return v, omega


# --------------------------------------------------------------------------- controller


@dataclass
class MotionController:
    """Turns the requested motion mode into wheel commands.

    Attributes:
        options: Speeds and tuning.
        wander: The exploration behaviour.
        planner: The path planner (``None``: planned mode falls back to stopping).
        goals: Goals for planned motion, visited in turn and cyclically.
        mode: The current mode.
    """

    options: MotionOptions
    wander: Wander
    planner: GridPlanner | None
    goals: list[tuple[float, float]]
    mode: MotionMode = "random"
    speed: float | None = None
    _pursuit: PurePursuit | None = None
    _goal_index: int = 0
    _failures: int = 0

    def set_mode(
        self,
        mode: MotionMode,
        goals: list[tuple[float, float]] | None = None,
        speed: float | None = None,
    ) -> None:
        """Switch behaviour; new goals replace the goal list and drop the current path."""
        if goals:
            self.goals = list(goals)
            self._goal_index = 0
            self._pursuit = None
        if mode != self.mode:
            self._pursuit = None
        self.mode = mode
        self.speed = speed

    def _next_path(self, pose: tuple[float, float, float]) -> PurePursuit | None:
        if self.planner is None or not self.goals:
            return None
        for _ in range(len(self.goals)):
            goal = self.goals[self._goal_index % len(self.goals)]
            self._goal_index += 1
            if math.hypot(goal[0] - pose[0], goal[1] - pose[1]) <= self.options.goal_tolerance_m:
                continue
            path = self.planner.plan((pose[0], pose[1]), goal, method=self.options.planner)
            if path is not None:
                return PurePursuit(path=path, options=self.options)
        return None

    def velocity(
        self,
        pose: tuple[float, float, float],
        angles: FloatArray,
        ranges: FloatArray,
        dt: float,
    ) -> tuple[float, float]:
        """``(v, ω)`` for the current mode.

        Args:
            pose: The pose used for path tracking (metres, radians).
            angles: ``(B,)`` latest range-reading angles in the robot frame.
            ranges: ``(B,)`` latest ranges, metres.
            dt: Time until the next command, seconds.

        Returns:
            Translational and rotational velocity, m/s and rad/s.
        """
        if self.mode == "stop":
            return 0.0, 0.0
        if self.mode == "random":
            v, w = self.wander.velocity(angles, ranges, dt)
        else:
            if self._pursuit is None or self._pursuit.done(pose):
                self._pursuit = self._next_path(pose)
            if self._pursuit is None:
                return 0.0, 0.0
            v, w = self._pursuit.velocity(pose)
            # never drive into something the sensors see in the way (people on the path)
            clearance, _, _ = self.wander._summary(angles, ranges)
            if clearance < 0.6 * self.options.stop_distance_m:
                v = 0.0
        if self.speed is not None and v > 0:
            v = min(v, self.speed)
        return v, w
