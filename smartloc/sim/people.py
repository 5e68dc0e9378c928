"""People: discs walking waypoint loops or wandering, and crowds gathering round the robot.

Every person has a radius and a walking speed drawn once from the world's ranges, and a route
(assigned round-robin over the world's routes). On a loop a person walks at constant speed
along the closed polyline (on every second lap of the assignment the other way round),
starting at a random point. A wanderer walks straight with a slowly drifting random heading
and turns away when the next step would leave its region or come within its radius of a wall.

A crowd event (:class:`~smartloc.sim.world.CrowdEvent`) takes the ``count`` people nearest to
the robot at its start time off their routes: they walk round obstacles (down the planner's
distance field from the robot's position) to evenly spaced places ``distance_m`` from the
robot, stay there until ``duration_s`` after the start, then walk back the way they came and
resume their routes. Nobody walks into the robot: a person whose next step would come too close
walks round it on a circle at a safe distance (and waits only when a wall leaves no room).

Walkers give way to each other: a person on a route whose next step would come within both
radii (+5 cm) of another walker walks round that person instead (passing on a fixed side when
they meet head on) and, after two seconds of waiting, squeezes past so a narrow route never
blocks for ever. The people of a crowd (gathering, standing round the robot, or walking back
after it) neither give way nor block the others, so a crowd always disperses.

Randomness: person ``i`` draws from its own generator spawned from the people's
:class:`numpy.random.SeedSequence`, so adding people never changes the draws (size, speed,
start) of the ones already there.
The stepping is scalar Python on purpose: a few dozen people cost less that way than numpy
calls on tiny arrays.
"""

from __future__ import annotations

import bisect
import itertools
import math
from dataclasses import dataclass, field

import numba
import numpy as np
import numpy.typing as npt

from smartloc.sim.geometry import inside_polygon
from smartloc.sim.motion import GridPlanner
from smartloc.sim.world import CrowdEvent, LoopRoute, SimWorld, WanderRoute

__all__ = ["Crowd", "Person", "PersonState"]

FloatArray = npt.NDArray[np.float64]


@numba.njit(cache=True, nogil=True)
def _conflict_kernel(
    rows: FloatArray, hit: npt.NDArray[np.bool_]
) -> None:  # pragma: no cover - compiled; tested through the crowd tests
    """``hit[i, j]``: person i's proposed step comes too close to walker j (and closer)."""
    n = rows.shape[0]
    for i in range(n):
        tx, ty = rows[i, 2], rows[i, 3]
        if tx == rows[i, 0] and ty == rows[i, 1]:
            continue
        for j in range(n):
            if j == i or rows[j, 5] == 0.0:
                continue
            keep = rows[i, 4] + rows[j, 4] + 0.05
            ahead = np.sqrt((tx - rows[j, 0]) ** 2 + (ty - rows[j, 1]) ** 2)
            if ahead < keep:
                now = np.sqrt((rows[i, 0] - rows[j, 0]) ** 2 + (rows[i, 1] - rows[j, 1]) ** 2)
                hit[i, j] = ahead < now


class PersonState:
    """What a person is doing (integer codes)."""

    ROUTE = 0
    TO_CROWD = 1
    AT_CROWD = 2
    RETURNING = 3


@dataclass
class _Loop:
    xs: list[float]
    ys: list[float]
    cum: list[float]

    @classmethod
    def of(cls, waypoints: list[tuple[float, float]]) -> _Loop:
        pts = [*waypoints, waypoints[0]]
        cum = [0.0]
        for (x0, y0), (x1, y1) in itertools.pairwise(pts):
            cum.append(cum[-1] + math.hypot(x1 - x0, y1 - y0))
        return cls([p[0] for p in pts], [p[1] for p in pts], cum)

    @property
    def length(self) -> float:
        return self.cum[-1]

    def at(self, s: float) -> tuple[float, float]:
        s = s % self.cum[-1]
        k = min(max(bisect.bisect_right(self.cum, s) - 1, 0), len(self.cum) - 2)
        seg = self.cum[k + 1] - self.cum[k]
        t = 0.0 if seg <= 0 else (s - self.cum[k]) / seg
        return (
            self.xs[k] + t * (self.xs[k + 1] - self.xs[k]),
            self.ys[k] + t * (self.ys[k + 1] - self.ys[k]),
        )


@dataclass
class Person:
    """One simulated person.

    Attributes:
        index: Position in the crowd (0-based).
        radius: Body radius, metres.
        speed: Walking speed, m/s.
        route: The route followed.
        rng: This person's own generator.
        x: Current x, metres.
        y: Current y, metres.
        state: A :class:`PersonState` code.
    """

    index: int
    radius: float
    speed: float
    route: LoopRoute | WanderRoute
    rng: np.random.Generator
    x: float = 0.0
    y: float = 0.0
    heading: float = 0.0
    direction: int = 1
    s: float = 0.0
    state: int = PersonState.ROUTE
    trail: list[tuple[float, float]] = field(default_factory=list)
    slot: tuple[float, float] | None = None  # (bearing from the robot rad, distance m)
    waited: float = 0.0  # seconds spent waiting for another walker
    release_time: float = 0.0


class Crowd:
    """All the people of a world, stepped together.

    Args:
        world: The world (routes, people ranges, crowd events).
        count: Number of people.
        seed_sequence: Where every person's generator is spawned from.
        planner: Planner whose grid guides people round obstacles during crowd events.
        robot_radius: Robot radius, metres.
    """

    def __init__(
        self,
        world: SimWorld,
        count: int,
        seed_sequence: np.random.SeedSequence,
        planner: GridPlanner | None,
        robot_radius: float,
    ) -> None:
        self.world = world
        self.planner = planner
        self.robot_radius = robot_radius
        routes = world.model.routes
        spec = world.model.people
        if count > 0 and not routes:
            raise ValueError(f"world {world.name!r} has no routes for {count} people")
        self._loops = {r.id: _Loop.of(r.waypoints) for r in routes if isinstance(r, LoopRoute)}
        self._regions = {
            r.id: np.ascontiguousarray(r.region, dtype=np.float64)
            for r in routes
            if isinstance(r, WanderRoute)
        }
        self.people: list[Person] = []
        for i, child in enumerate(seed_sequence.spawn(count)):
            rng = np.random.default_rng(child)
            route = routes[i % len(routes)]
            person = Person(
                index=i,
                radius=float(rng.uniform(*spec.radius_m)),
                speed=float(rng.uniform(*spec.speed_mps)),
                route=route,
                rng=rng,
            )
            if isinstance(route, LoopRoute):
                loop = self._loops[route.id]
                person.s = float(rng.uniform(0.0, loop.length))
                person.direction = 1 if (i // len(routes)) % 2 == 0 else -1
                person.x, person.y = loop.at(person.s)
            else:
                person.x, person.y = self._random_point(route.id, person.radius, rng)
                person.heading = float(rng.uniform(-math.pi, math.pi))
            self.people.append(person)
        self._events = sorted(
            (e for e in world.model.events if isinstance(e, CrowdEvent)), key=lambda e: e.time_s
        )
        self._next_event = 0
        self._field: FloatArray | None = None
        self._field_time = 0.0

    def _random_point(
        self, region_id: str, radius: float, rng: np.random.Generator
    ) -> tuple[float, float]:
        region = self._regions[region_id]
        lo, hi = region.min(axis=0), region.max(axis=0)
        for _ in range(200):
            x, y = (float(v) for v in rng.uniform(lo, hi))
            if inside_polygon(x, y, region) and self.world.clearance_at(x, y) > radius + 0.05:
                return x, y
        cx, cy = region.mean(axis=0)
        return float(cx), float(cy)

    # ------------------------------------------------------------------ state
    def discs(self) -> FloatArray:
        """``(P, 3)`` people as discs ``x, y, r`` for the sensors."""
        if not self.people:
            return np.zeros((0, 3))
        return np.array([(p.x, p.y, p.radius) for p in self.people], dtype=np.float64)

    # ------------------------------------------------------------------ stepping
    def step(self, t: float, dt: float, robot_xy: tuple[float, float]) -> None:
        """Advance everyone from time ``t`` to ``t + dt``.

        Args:
            t: Current time, seconds.
            dt: Step, seconds.
            robot_xy: The robot's true position, metres.
        """
        while self._next_event < len(self._events) and self._events[self._next_event].time_s <= t:
            self._start_crowd(self._events[self._next_event], robot_xy)
            self._next_event += 1
        rx, ry = robot_xy
        keep_off = self.robot_radius + 0.05
        # people in a crowd follow the robot: refresh where "towards the robot" is
        if (
            self._field is not None
            and self.planner is not None
            and t >= self._field_time + 2.0
            and any(p.state == PersonState.TO_CROWD for p in self.people)
        ):
            self._field = self.planner.distance_field(robot_xy)
            self._field_time = t
        proposals: list[tuple[float, float] | None] = []
        for p in self.people:
            target = self._propose(p, t, dt, robot_xy)
            if target is not None:
                ahead = math.hypot(target[0] - rx, target[1] - ry)
                if ahead < p.radius + keep_off and ahead < math.hypot(p.x - rx, p.y - ry):
                    # the robot is in the way: walk round it instead of through it
                    target = self._detour(p, target, robot_xy, p.radius + keep_off, p.speed * dt)
            proposals.append(target)
        conflicts = self._conflicts(proposals)
        for i, p in enumerate(self.people):
            target = proposals[i]
            if target is None:
                continue  # nothing to do, or no room to pass the robot: wait
            if conflicts[i] and p.state == PersonState.ROUTE:
                passing = self._give_way(p, target, dt, conflicts[i])
                if passing is None and p.waited < 2.0:
                    p.waited += dt  # wait for the other to pass
                    continue
                if passing is not None:
                    target = passing
                # after two seconds of waiting, squeeze past (a crowd on a narrow route
                # must not block for ever)
            else:
                p.waited = 0.0
            if p.state == PersonState.ROUTE and isinstance(p.route, LoopRoute):
                p.s += p.direction * p.speed * dt
            elif p.state == PersonState.TO_CROWD:
                p.trail.append((p.x, p.y))
            p.x, p.y = target

    def _conflicts(self, proposals: list[tuple[float, float] | None]) -> list[list[int]]:
        """For each person, the walkers its proposed step would run into (start-of-step)."""
        n = len(self.people)
        if n < 2:
            return [[] for _ in range(n)]
        rows = []
        for p, q in zip(self.people, proposals, strict=True):
            tx, ty = (p.x, p.y) if q is None else q
            # a crowd's people (gathering, standing, dispersing) neither block nor give way:
            # twelve people released at once from a 0.75 m ring are closer to each other than
            # two radii, and giving way among themselves pushed them onto the robot and held
            # them there for good
            blocks = p.state == PersonState.ROUTE
            rows.append((p.x, p.y, tx, ty, p.radius, 1.0 if blocks else 0.0))
        hit = np.zeros((n, n), dtype=np.bool_)
        _conflict_kernel(np.array(rows, dtype=np.float64), hit)
        out: list[list[int]] = [[] for _ in range(n)]
        for i in np.flatnonzero(hit.any(axis=1)):
            out[int(i)] = [int(j) for j in np.flatnonzero(hit[i])]
        return out

    def _propose(
        self, p: Person, t: float, dt: float, robot_xy: tuple[float, float]
    ) -> tuple[float, float] | None:
        step = p.speed * dt
        if p.state == PersonState.ROUTE:
            if isinstance(p.route, LoopRoute):
                return self._loops[p.route.id].at(p.s + p.direction * step)
            return self._wander(p, dt)
        if p.state == PersonState.TO_CROWD:
            if t >= p.release_time:  # never got there (the robot moved on): give up
                p.state = PersonState.RETURNING
                return None
            return self._approach(p, step, robot_xy)
        if p.state == PersonState.AT_CROWD:
            if t >= p.release_time:
                p.state = PersonState.RETURNING
                return None
            # stay at the same place relative to the robot (it may turn or creep)
            assert p.slot is not None
            tx = robot_xy[0] + p.slot[1] * math.cos(p.slot[0])
            ty = robot_xy[1] + p.slot[1] * math.sin(p.slot[0])
            if (tx, ty) == (p.x, p.y) or self.world.clearance_at(tx, ty) < p.radius:
                return None
            dist = math.hypot(tx - p.x, ty - p.y)
            f = min(1.0, step / dist)
            return (p.x + (tx - p.x) * f, p.y + (ty - p.y) * f)
        # returning along the trail, newest point first
        while p.trail:
            gx, gy = p.trail[-1]
            dist = math.hypot(gx - p.x, gy - p.y)
            if dist > step:
                return (p.x + (gx - p.x) * step / dist, p.y + (gy - p.y) * step / dist)
            p.trail.pop()
            if not p.trail:
                return (gx, gy)
        p.state = PersonState.ROUTE
        return None

    def _give_way(
        self, p: Person, target: tuple[float, float], dt: float, others: list[int]
    ) -> tuple[float, float] | None:
        """Walk round the walkers in the way (people in a crowd are left alone)."""
        tx, ty = target
        for j in others:
            q = self.people[j]
            keep = p.radius + q.radius + 0.05
            # keep right: when the passing side is ambiguous go round counter-clockwise, so
            # two people meeting head on pass each other instead of mirroring
            detour = self._detour(p, (tx, ty), (q.x, q.y), keep, p.speed * dt, prefer=1.0)
            if detour is None:
                return None
            tx, ty = detour
        if math.hypot(tx - p.x, ty - p.y) < 0.2 * p.speed * dt:
            return None  # hemmed in: no real way round
        return (tx, ty)

    def _detour(
        self,
        p: Person,
        target: tuple[float, float],
        robot_xy: tuple[float, float],
        keep: float,
        step: float,
        prefer: float = 0.0,
    ) -> tuple[float, float] | None:
        """A step round the keep-off circle about ``robot_xy`` towards ``target``'s side.

        ``prefer`` (+1 counter-clockwise, -1 clockwise, 0 none) breaks the tie when the target
        lies nearly opposite, so two people meeting head on do not mirror each other.
        """
        rx, ry = robot_xy
        tx, ty = target
        here = math.atan2(p.y - ry, p.x - rx)
        there = here if math.hypot(tx - rx, ty - ry) < 1e-9 else math.atan2(ty - ry, tx - rx)
        rho = max(math.hypot(p.x - rx, p.y - ry), keep)
        turn = (there - here + math.pi) % (2 * math.pi) - math.pi
        if prefer and abs(turn) > 0.75 * math.pi:
            turn = math.copysign(abs(turn), prefer)
        angle = there if abs(turn) * rho <= step else here + math.copysign(step / rho, turn)
        nx, ny = rx + rho * math.cos(angle), ry + rho * math.sin(angle)
        if self.world.clearance_at(nx, ny) < p.radius:
            return None
        return (nx, ny)

    def _approach(
        self, p: Person, step: float, robot_xy: tuple[float, float]
    ) -> tuple[float, float] | None:
        """Walk to the slot: down the distance field when far, round the robot when near."""
        assert p.slot is not None
        angle, radius = p.slot
        rx, ry = robot_xy
        dx, dy = p.x - rx, p.y - ry
        rho = math.hypot(dx, dy)
        if rho > 1.6 and self._field is not None:
            return self._descend(p, step, robot_xy)
        phi = math.atan2(dy, dx)
        dphi = (angle - phi + math.pi) % (2 * math.pi) - math.pi
        if abs(rho - radius) > 0.05:
            # radially to the ring first, so nobody crosses the robot
            new_rho = rho - math.copysign(min(step, abs(rho - radius)), rho - radius)
            nx, ny = rx + new_rho * math.cos(phi), ry + new_rho * math.sin(phi)
        elif abs(dphi) * radius <= step:
            p.state = PersonState.AT_CROWD
            nx, ny = rx + radius * math.cos(angle), ry + radius * math.sin(angle)
        else:
            new_phi = phi + math.copysign(step / radius, dphi)
            nx, ny = rx + radius * math.cos(new_phi), ry + radius * math.sin(new_phi)
        if self.world.clearance_at(nx, ny) < p.radius:
            return None
        return (nx, ny)

    def _wander(self, p: Person, dt: float) -> tuple[float, float] | None:
        p.heading += float(p.rng.normal(0.0, 0.6 * math.sqrt(dt)))
        step = p.speed * dt
        region = self._regions[p.route.id]
        if not inside_polygon(p.x, p.y, region):
            # pushed out of the region (walking round someone): head back to its middle
            cx, cy = (float(v) for v in region.mean(axis=0))
            p.heading = math.atan2(cy - p.y, cx - p.x)
            nx, ny = p.x + step * math.cos(p.heading), p.y + step * math.sin(p.heading)
            return None if self.world.clearance_at(nx, ny) < p.radius else (nx, ny)
        nx, ny = p.x + step * math.cos(p.heading), p.y + step * math.sin(p.heading)
        if not inside_polygon(nx, ny, region) or (
            self.world.clearance_at(nx, ny) < p.radius + 0.05
        ):
            p.heading += math.pi + float(p.rng.uniform(-math.pi / 2, math.pi / 2))
            return None
        return (nx, ny)

    def _descend(
        self, p: Person, step: float, robot_xy: tuple[float, float]
    ) -> tuple[float, float]:
        assert self._field is not None and self.planner is not None
        planner = self.planner
        r, c = planner.cell_of((p.x, p.y))
        h, w = self._field.shape
        best = (math.inf, r, c)
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if 0 <= rr < h and 0 <= cc < w and self._field[rr, cc] < best[0]:
                    best = (float(self._field[rr, cc]), rr, cc)
        if not math.isfinite(best[0]) or (best[1], best[2]) == (r, c):
            tx, ty = robot_xy
        else:
            tx, ty = planner.centre_of((best[1], best[2]))
        dx, dy = tx - p.x, ty - p.y
        norm = math.hypot(dx, dy)
        if norm < 1e-9:
            return (p.x, p.y)
        f = min(step, norm) / norm
        return (p.x + dx * f, p.y + dy * f)

    def _start_crowd(self, event: CrowdEvent, robot_xy: tuple[float, float]) -> None:
        free = [p for p in self.people if p.state == PersonState.ROUTE]
        if not free:
            return
        rx, ry = robot_xy
        free.sort(key=lambda p: (math.hypot(p.x - rx, p.y - ry), p.index))
        chosen = free[: event.count]
        n_slots = max(16, 2 * len(chosen))
        angles = 2 * math.pi * np.arange(n_slots) / n_slots
        slots = np.stack(
            [rx + event.distance_m * np.cos(angles), ry + event.distance_m * np.sin(angles)], axis=1
        )
        widest = max(p.radius for p in chosen)
        ok = self.world.clearance(slots) > widest + 0.02
        candidates = [i for i in range(n_slots) if ok[i]]
        if not candidates:
            return
        # spread the people evenly over the usable slots (one person per slot)
        picks = list(
            dict.fromkeys(
                candidates[int(k * len(candidates) / len(chosen))] for k in range(len(chosen))
            )
        )
        if self.planner is not None:
            self._field = self.planner.distance_field((rx, ry))
            self._field_time = event.time_s
        for person, slot in zip(chosen, picks, strict=False):
            person.state = PersonState.TO_CROWD
            person.slot = (float(angles[slot]), event.distance_m)
            person.trail = [(person.x, person.y)]
            person.release_time = event.time_s + event.duration_s
