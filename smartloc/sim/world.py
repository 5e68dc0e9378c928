"""World files: the YAML model of a simulated building, its validation and its geometry.

A world file describes the static building (walls and obstacles as polylines, polygons, arcs
and circles), named rooms, convex subdivisions (given, or computed from a free-space polygon
by :mod:`smartloc.sim.subdivision`), the routes people walk, how many people there are, the
robot's start, scripted events (a crowd gathering around the robot, a kidnapping) and goals for
planned motion. Lengths are metres, angles in the file are degrees.

Load with :func:`load_world` (a path, or the name of a bundled world); errors name the file,
line, column and key. :func:`build_world` turns the validated model into a :class:`SimWorld`
holding flat geometry arrays for the sensors.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field, model_validator

from smartloc.errors import ConfigError, Diagnostic
from smartloc.filekinds import other_kind
from smartloc.maps.grid import OccupancyGrid
from smartloc.sim.geometry import (
    Shapes,
    clearance,
    is_convex,
    point_in_polygon,
    polygon_area,
    polygon_centroid,
    segments_from_polyline,
)
from smartloc.sim.subdivision import Cell, convex_subdivision
from smartloc.yamlfile import load_model, load_yaml, validate_located

__all__ = [
    "Arc",
    "AutoSubdivisions",
    "Circle",
    "CrowdEvent",
    "GivenSubdivision",
    "KidnapEvent",
    "LoopRoute",
    "PeopleSpec",
    "Polygon",
    "Polyline",
    "RobotSpec",
    "Room",
    "ScenarioEvent",
    "SimWorld",
    "WanderRoute",
    "World",
    "build_world",
    "bundled_worlds",
    "bundled_worlds_dir",
    "crowd_too_large",
    "inside_building",
    "load_world",
    "with_events",
    "world_checks",
    "world_schema",
]

FloatArray = npt.NDArray[np.float64]
Point = tuple[float, float]

_WORLDS_DIR = Path(__file__).resolve().parent / "worlds"


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Polyline(_Model):
    """A wall drawn as connected straight pieces."""

    kind: Literal["polyline"]
    points: list[Point] = Field(min_length=2, description="Vertices (x, y), metres.")
    closed: bool = Field(False, description="Join the last point back to the first.")


class Polygon(_Model):
    """A solid polygonal obstacle (a pillar, a desk block, a display case)."""

    kind: Literal["polygon"]
    points: list[Point] = Field(min_length=3, description="Vertices (x, y), metres.")


class Circle(_Model):
    """A solid round obstacle (a round exhibit, a column)."""

    kind: Literal["circle"]
    center: Point = Field(description="Centre (x, y), metres.")
    radius: float = Field(gt=0, description="Radius, metres.")


class Arc(_Model):
    """A thin curved wall: a circle's arc from ``start_deg`` counter-clockwise to ``end_deg``."""

    kind: Literal["arc"]
    center: Point = Field(description="Centre (x, y), metres.")
    radius: float = Field(gt=0, description="Radius, metres.")
    start_deg: float = Field(description="Start angle, degrees counter-clockwise from +x.")
    end_deg: float = Field(description="End angle, degrees; the arc runs counter-clockwise.")

    @property
    def sweep_rad(self) -> float:
        """Angular extent, radians, in ``(0, 2*pi]``."""
        sweep = (self.end_deg - self.start_deg) % 360.0
        return math.radians(360.0 if sweep == 0.0 else sweep)


Wall = Annotated[Polyline | Polygon | Circle | Arc, Field(discriminator="kind")]


class Room(_Model):
    """A named region, shown on renders and used as a wander area."""

    id: str = Field(min_length=1, description="Room name.")
    polygon: list[Point] = Field(min_length=3, description="Outline (x, y), metres.")


class GivenSubdivision(_Model):
    """A convex subdivision written in the file."""

    id: str = Field(min_length=1, description="Subdivision name, e.g. E1.")
    polygon: list[Point] = Field(min_length=3, description="Convex outline (x, y), metres.")


class AutoSubdivisions(_Model):
    """Compute convex subdivisions from the free-space polygon (ALGORITHMS.md I.1)."""

    free_space: list[Point] = Field(
        min_length=3, description="Simple polygon of the free space (x, y), metres."
    )
    rule: Literal["shortest", "incoming"] = Field(
        "shortest", description="Which wall of a reflex corner to extend [G]."
    )
    merge: bool = Field(True, description="Merge neighbours whose union is convex.")


class LoopRoute(_Model):
    """People walk round a closed loop of waypoints, again and again."""

    id: str = Field(min_length=1)
    kind: Literal["loop"]
    waypoints: list[Point] = Field(min_length=2, description="Loop vertices (x, y), metres.")


class WanderRoute(_Model):
    """People wander at random inside a region, turning away from walls."""

    id: str = Field(min_length=1)
    kind: Literal["wander"]
    region: list[Point] = Field(min_length=3, description="Region outline (x, y), metres.")


Route = Annotated[LoopRoute | WanderRoute, Field(discriminator="kind")]


class PeopleSpec(_Model):
    """How many people walk in the world and how they look and move."""

    count: int = Field(0, ge=0, description="Default number of people (override: --people).")
    max_count: int = Field(50, ge=0, description="Most people the world has room for.")
    radius_m: tuple[float, float] = Field(
        (0.2, 0.28), description="Body radius range (uniform), metres."
    )
    speed_mps: tuple[float, float] = Field(
        (0.5, 1.2), description="Walking speed range (uniform), m/s."
    )

    @model_validator(mode="after")
    def _ranges(self) -> PeopleSpec:
        for name in ("radius_m", "speed_mps"):
            lo, hi = getattr(self, name)
            if not 0 < lo <= hi:
                raise ValueError(f"{name} must be [low, high] with 0 < low <= high")
        if self.count > self.max_count:
            raise ValueError(f"count {self.count} is above max_count {self.max_count}")
        return self


class RobotSpec(_Model):
    """The robot's start and body."""

    start: tuple[float, float, float] = Field(description="Start pose (x m, y m, heading deg).")
    radius_m: float = Field(0.3, gt=0, description="Body radius, metres.")


class CrowdEvent(_Model):
    """``count`` people leave their routes at ``time_s``, surround the robot, then go back."""

    kind: Literal["crowd"]
    time_s: float = Field(ge=0, description="When the people start converging, seconds.")
    duration_s: float = Field(gt=0, description="How long they stay around the robot, seconds.")
    count: int = Field(ge=1, description="How many people gather (the nearest ones).")
    distance_m: float = Field(
        0.9, gt=0, description="Distance of the people's centres from the robot, metres."
    )


class KidnapEvent(_Model):
    """At ``time_s`` the robot is carried to ``to``; odometry does not notice."""

    kind: Literal["kidnap"]
    time_s: float = Field(ge=0, description="When, seconds.")
    to: tuple[float, float, float] = Field(description="New pose (x m, y m, heading deg).")


Event = Annotated[CrowdEvent | KidnapEvent, Field(discriminator="kind")]
#: A scripted event of a world or scenario (``kind: crowd`` or ``kind: kidnap``).
ScenarioEvent = Event


class World(_Model):
    """A simulated world file."""

    name: str = Field(min_length=1, description="World name.")
    description: str = Field("", description="One paragraph for people.")
    walls: list[Wall] = Field(min_length=1, description="Static geometry the sensors see.")
    rooms: list[Room] = Field(default_factory=list)
    subdivisions: AutoSubdivisions | list[GivenSubdivision] | None = Field(
        None, description="Convex subdivisions: computed (free_space) or given."
    )
    routes: list[Route] = Field(default_factory=list)
    people: PeopleSpec = Field(default_factory=PeopleSpec)
    robot: RobotSpec
    events: list[Event] = Field(default_factory=list)
    goals: list[Point] = Field(default_factory=list, description="Goals for planned motion.")
    grid_resolution_m: float = Field(0.05, gt=0, description="Rasterised map cell, metres.")


# --------------------------------------------------------------------------- geometry


@dataclass(frozen=True, eq=False)
class SimWorld:
    """A validated world, ready for the sensors.

    Attributes:
        model: The validated file contents.
        shapes: Static geometry as flat arrays.
        solid_polygons: Filled polygon obstacles (for rasterising).
        cells: The convex subdivisions (empty when the world has none).
        bounds: ``(xmin, ymin, xmax, ymax)`` of all walls, metres.
        source: Where the world came from (a path, or ``bundled:NAME``).
    """

    model: World
    shapes: Shapes
    solid_polygons: tuple[FloatArray, ...]
    cells: tuple[Cell, ...]
    bounds: tuple[float, float, float, float]
    source: str
    _solid_xy: FloatArray = field(init=False, repr=False)
    _solid_start: npt.NDArray[np.int64] = field(init=False, repr=False)

    @property
    def name(self) -> str:
        """The world's name."""
        return self.model.name

    def __post_init__(self) -> None:
        polys = self.solid_polygons
        xy = np.vstack(polys) if polys else np.zeros((0, 2))
        start = np.cumsum([0] + [len(p) for p in polys]).astype(np.int64)
        object.__setattr__(self, "_solid_xy", np.ascontiguousarray(xy, dtype=np.float64))
        object.__setattr__(self, "_solid_start", start)

    def clearance(self, points: npt.ArrayLike) -> FloatArray:
        """``(N,)`` distance from each point to the nearest wall (negative in a solid polygon)."""
        return clearance(points, self.shapes, self._solid_xy, self._solid_start)

    def clearance_at(self, x: float, y: float) -> float:
        """The clearance of one point, metres (see :meth:`clearance`)."""
        return float(self.clearance(np.array([[x, y]]))[0])


def _shapes(model: World) -> tuple[Shapes, tuple[FloatArray, ...]]:
    segs: list[FloatArray] = []
    arcs: list[list[float]] = []
    discs: list[list[float]] = []
    polys: list[FloatArray] = []
    for wall in model.walls:
        if isinstance(wall, Polyline):
            segs.append(segments_from_polyline(wall.points, wall.closed))
        elif isinstance(wall, Polygon):
            pts = np.asarray(wall.points, dtype=np.float64)
            segs.append(segments_from_polyline(pts, True))
            polys.append(pts)
        elif isinstance(wall, Circle):
            discs.append([wall.center[0], wall.center[1], wall.radius])
        else:
            start = math.radians(wall.start_deg)
            arcs.append([wall.center[0], wall.center[1], wall.radius, start, wall.sweep_rad])
    shapes = Shapes(
        segments=np.ascontiguousarray(np.vstack(segs) if segs else np.zeros((0, 4))),
        arcs=np.ascontiguousarray(np.array(arcs, dtype=np.float64).reshape(-1, 5)),
        discs=np.ascontiguousarray(np.array(discs, dtype=np.float64).reshape(-1, 3)),
    )
    return shapes, tuple(polys)


def _cells(model: World) -> tuple[Cell, ...]:
    spec = model.subdivisions
    if spec is None:
        return ()
    if isinstance(spec, AutoSubdivisions):
        return tuple(convex_subdivision(spec.free_space, rule=spec.rule, merge=spec.merge))
    out = []
    for given in spec:
        poly = np.asarray(given.polygon, dtype=np.float64)
        if polygon_area(poly) < 0:
            poly = poly[::-1].copy()
        out.append(
            Cell(
                id=given.id,
                polygon=poly,
                centroid=polygon_centroid(poly),
                area=abs(polygon_area(poly)),
            )
        )
    return tuple(out)


def build_world(model: World, source: str = "<memory>") -> SimWorld:
    """Turn a validated world model into sensor-ready geometry.

    Args:
        model: The validated world.
        source: Where it came from, for messages.

    Returns:
        The world with its flat geometry and subdivisions.
    """
    shapes, polys = _shapes(model)
    return SimWorld(
        model=model,
        shapes=shapes,
        solid_polygons=polys,
        cells=_cells(model),
        bounds=shapes.bounds(),
        source=source,
    )


# --------------------------------------------------------------------------- checks


def _self_intersecting(poly: FloatArray) -> bool:
    segs = segments_from_polyline(poly, True)
    n = len(segs)
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            p, r = segs[i, :2], segs[i, 2:] - segs[i, :2]
            q, s = segs[j, :2], segs[j, 2:] - segs[j, :2]
            denom = r[0] * s[1] - r[1] * s[0]
            if abs(denom) < 1e-12:
                continue
            w = q - p
            t = (w[0] * s[1] - w[1] * s[0]) / denom
            u = (w[0] * r[1] - w[1] * r[0]) / denom
            if 1e-9 < t < 1 - 1e-9 and 1e-9 < u < 1 - 1e-9:
                return True
    return False


def _path_clearance(
    world: SimWorld, points: FloatArray, closed: bool, step: float
) -> tuple[float, FloatArray]:
    """Smallest clearance along a polyline sampled every ``step`` metres, and where it is."""
    segs = segments_from_polyline(points, closed)
    samples = []
    for a0, a1, b0, b1 in segs:
        n = max(2, int(math.hypot(b0 - a0, b1 - a1) / step) + 1)
        t = np.linspace(0.0, 1.0, n)[:, None]
        samples.append(np.array([a0, a1]) + t * np.array([b0 - a0, b1 - a1]))
    q = np.vstack(samples)
    clear = world.clearance(q)
    k = int(np.argmin(clear))
    return float(clear[k]), q[k]


def inside_building(world: SimWorld) -> Callable[[float, float], bool]:
    """A test for "inside the walls, in free space", on the world's raster (cells >= 0.1 m).

    A point beyond the outer walls has a positive clearance too; this is the check that says
    it is outside (goals, kidnap targets and demo scenarios use it).

    Args:
        world: The world.

    Returns:
        ``inside(x, y)``: True where the raster cell of ``(x, y)`` is free.
    """
    return _inside_grid(_check_raster(world))


def _check_raster(world: SimWorld) -> OccupancyGrid:
    """The world rasterised for the checks (cells of the world's resolution, >= 0.1 m)."""
    from smartloc.sim.rasterize import rasterize_world

    return rasterize_world(world, max(world.model.grid_resolution_m, 0.1))


def _inside_grid(grid: OccupancyGrid) -> Callable[[float, float], bool]:
    free = grid.free

    def inside(x: float, y: float) -> bool:
        rc = grid.world_to_cell([x, y])
        if not bool(grid.contains_cell(rc)):
            return False
        return bool(free[int(rc[0]), int(rc[1])])

    return inside


#: free_space may differ from the raster by this much before the check reports it, m².
_FREE_SPACE_SLACK_M2 = 0.25


def _free_space_diagnostics(poly: FloatArray, grid: OccupancyGrid) -> list[Diagnostic]:
    """free_space reaching beyond the walls, or leaving free space out (no subdivision there)."""
    rows, cols = np.indices(grid.values.shape)
    rc = np.stack([rows.ravel(), cols.ravel()], axis=-1)
    centres = grid.cell_to_world(rc)
    inside = point_in_polygon(centres, poly)
    cell = grid.resolution**2
    outside_walls = inside & grid.unknown.ravel()
    uncovered = ~inside & grid.free.ravel()
    out: list[Diagnostic] = []
    for mask, what, hint in (
        (
            outside_walls,
            "reaches beyond the walls",
            "trace free_space along the outline of the walls (the same corners as the outer"
            " polyline, e.g. with a YAML anchor as in docs/simulator.md)",
        ),
        (
            uncovered,
            "leaves free space out: no subdivision covers it, so LEM cannot locate the robot there",
            "trace free_space along the outline of the walls, every room included",
        ),
    ):
        area = float(mask.sum()) * cell
        if area > _FREE_SPACE_SLACK_M2:
            x, y = centres[int(np.flatnonzero(mask)[0])]
            out.append(
                Diagnostic(
                    f"free_space {what} ({area:.1f} m², e.g. near ({x:.1f}, {y:.1f}))",
                    path=("subdivisions", "free_space"),
                    hint=hint,
                )
            )
    return out


def crowd_too_large(
    count: int, most: int, path: tuple[str | int, ...], world: str | None = None
) -> Diagnostic:
    """The problem of a crowd of ``count`` people in a world that holds at most ``most``.

    Args:
        count: The people the crowd gathers.
        most: The world's ``people.max_count``.
        path: The key path of the crowd's ``count``.
        world: The world's name, for a file that is not the world's own (a demo scenario).

    Returns:
        The located diagnostic with the fix.
    """
    where = "the world holds" if world is None else f"world {world!r} holds"
    limit = "people.max_count" if world is None else "its people.max_count"
    return Diagnostic(
        f"a crowd of {count} people, but {where} at most {most} ({limit})",
        path=path,
        hint=f"gather {most} people or fewer, or raise people.max_count"
        + ("" if world is None else " in the world"),
    )


def world_checks(model: World) -> Iterable[Diagnostic]:
    """Semantic checks of a world (ids, free start and goals, walkable routes, subdivisions).

    Args:
        model: The validated world.

    Returns:
        One diagnostic per problem, with the key path of the offending value.
    """
    out: list[Diagnostic] = []
    shapes, polys = _shapes(model)
    world = SimWorld(model, shapes, polys, (), shapes.bounds(), "<check>")
    seen: dict[str, int] = {}
    for i, route in enumerate(model.routes):
        if route.id in seen:
            out.append(
                Diagnostic(
                    f"route id {route.id!r} is used twice (first at routes[{seen[route.id]}])",
                    path=("routes", i, "id"),
                    hint="give every route its own id",
                )
            )
        seen.setdefault(route.id, i)
    widest = model.people.radius_m[1]
    for i, route in enumerate(model.routes):
        if isinstance(route, LoopRoute):
            clear, where = _path_clearance(world, np.asarray(route.waypoints), True, 0.05)
            if clear < widest:
                out.append(
                    Diagnostic(
                        f"route {route.id!r} passes {max(clear, 0.0):.2f} m from a wall near "
                        f"({where[0]:.2f}, {where[1]:.2f}); people of radius {widest} m would "
                        "walk through it",
                        path=("routes", i, "waypoints"),
                        hint="move the waypoints away from walls and obstacles",
                    )
                )
        else:
            region = np.asarray(route.region, dtype=np.float64)
            if abs(polygon_area(region)) < 1.0:
                out.append(
                    Diagnostic(
                        f"wander region {route.id!r} is smaller than 1 m²",
                        path=("routes", i, "region"),
                        hint="give it a larger outline",
                    )
                )
    if model.people.count > 0 and not model.routes:
        out.append(
            Diagnostic(
                "people.count is above 0 but the world has no routes to walk",
                path=("people", "count"),
                hint="add a loop or wander route, or set count to 0",
            )
        )
    x, y, _ = model.robot.start
    if float(world.clearance([(x, y)])[0]) < model.robot.radius_m:
        out.append(
            Diagnostic(
                f"the robot's start ({x}, {y}) is within its radius of a wall",
                path=("robot", "start"),
                hint="move the start into free space",
            )
        )
    raster = _check_raster(world)
    inside = _inside_grid(raster)
    for i, goal in enumerate(model.goals):
        if not inside(goal[0], goal[1]):
            out.append(
                Diagnostic(
                    f"goal ({goal[0]}, {goal[1]}) cannot be reached from the robot's start",
                    path=("goals", i),
                    hint="put the goal inside the walls, in the robot's part of the building",
                )
            )
        elif float(world.clearance([goal])[0]) < model.robot.radius_m:
            out.append(
                Diagnostic(
                    f"goal ({goal[0]}, {goal[1]}) is within the robot's radius of a wall",
                    path=("goals", i),
                    hint="move the goal into free space",
                )
            )
    for i, event in enumerate(model.events):
        closest = model.robot.radius_m + widest + 0.05
        if isinstance(event, CrowdEvent) and event.distance_m < closest:
            out.append(
                Diagnostic(
                    f"crowd distance {event.distance_m} m is too close: people of radius "
                    f"{widest} m would touch the robot (radius {model.robot.radius_m} m)",
                    path=("events", i, "distance_m"),
                    hint=f"use at least {closest:.2f} m",
                )
            )
        if isinstance(event, CrowdEvent) and event.count > model.people.max_count:
            out.append(crowd_too_large(event.count, model.people.max_count, ("events", i, "count")))
        if isinstance(event, KidnapEvent):
            tx, ty, _ = event.to
            if not inside(tx, ty):
                out.append(
                    Diagnostic(
                        f"kidnap target ({tx}, {ty}) is outside the robot's part of the building",
                        path=("events", i, "to"),
                        hint="carry the robot to a free place inside the walls",
                    )
                )
            elif float(world.clearance([(tx, ty)])[0]) < model.robot.radius_m:
                out.append(
                    Diagnostic(
                        f"kidnap target ({tx}, {ty}) is within the robot's radius of a wall",
                        path=("events", i, "to"),
                        hint="carry the robot into free space",
                    )
                )
    spec = model.subdivisions
    if isinstance(spec, AutoSubdivisions):
        poly = np.asarray(spec.free_space, dtype=np.float64)
        if _self_intersecting(poly):
            out.append(
                Diagnostic(
                    "free_space crosses itself; it must be a simple polygon (no holes)",
                    path=("subdivisions", "free_space"),
                    hint="list the outline's corners in order, once each",
                )
            )
        elif abs(polygon_area(poly)) < 1e-6:
            out.append(
                Diagnostic(
                    "free_space has no area",
                    path=("subdivisions", "free_space"),
                    hint="list at least three corners that are not on one line",
                )
            )
        else:
            out.extend(_free_space_diagnostics(poly, raster))
    elif isinstance(spec, list):
        first: dict[str, int] = {}
        for i, given in enumerate(spec):
            if given.id in first:
                out.append(
                    Diagnostic(
                        f"subdivision id {given.id!r} is used twice (first at "
                        f"subdivisions[{first[given.id]}])",
                        path=("subdivisions", i, "id"),
                        hint="give every subdivision its own id",
                    )
                )
            first.setdefault(given.id, i)
            if not is_convex(given.polygon):
                out.append(
                    Diagnostic(
                        f"subdivision {given.id!r} is not convex",
                        path=("subdivisions", i, "polygon"),
                        hint="split it, or let smartloc compute the subdivisions (free_space)",
                    )
                )
    return out


# --------------------------------------------------------------------------- loading


def with_events(
    world: SimWorld, events: Iterable[CrowdEvent | KidnapEvent], *, keep_own: bool = True
) -> SimWorld:
    """The same world with other scripted events (a scenario on top of a world file).

    Args:
        world: The world.
        events: Events to add.
        keep_own: Keep the world file's own events (``False``: replace them).

    Returns:
        The world with the events, checked like the file's own.

    Raises:
        ConfigError: An event does not fit the world (e.g. a kidnap target inside a wall).
    """
    merged = [*(world.model.events if keep_own else ()), *events]
    model = World.model_validate({**world.model.model_dump(), "events": [
        e.model_dump() for e in merged
    ]})  # fmt: skip
    problems = [d for d in world_checks(model) if d.path[:1] == ("events",)]
    if problems:
        raise ConfigError([replace(d, file=f"{world.source} (scenario events)") for d in problems])
    return build_world(model, source=world.source)


def world_schema() -> dict[str, object]:
    """The JSON Schema of world files (committed as docs/world.schema.json, for editors)."""
    schema = World.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "smartloc world file"
    return schema


def bundled_worlds_dir() -> Path:
    """The folder of the worlds shipped with smartloc."""
    return _WORLDS_DIR


def bundled_worlds() -> list[str]:
    """Names of the shipped worlds, sorted."""
    return sorted(p.stem for p in _WORLDS_DIR.glob("*.yaml"))


def load_world(name_or_path: str | Path) -> SimWorld:
    """Load a world file, or a bundled world by name (``exhibition_hall``, ...).

    Args:
        name_or_path: A path to a YAML world file, or the name of a bundled world.

    Returns:
        The validated world with its geometry.

    Raises:
        ConfigError: The file is missing, is not valid YAML, or a value is wrong; every problem
            is reported with file, line, column and key path.
    """
    text = str(name_or_path)
    path = Path(name_or_path)
    if not path.is_file():
        bundled = _WORLDS_DIR / f"{text}.yaml"
        if "/" not in text and bundled.is_file():
            model = load_model(World, bundled, filename=f"bundled:{text}", checks=world_checks)
            return build_world(model, source=f"bundled:{text}")
        raise ConfigError.single(
            f"no world file or bundled world called {text!r}",
            file=text,
            hint="bundled worlds: " + ", ".join(bundled_worlds()),
        )
    doc = load_yaml(path, filename=text, error_cls=ConfigError, defer_duplicates=True)
    try:
        model = validate_located(World, doc, error_cls=ConfigError, checks=world_checks)
    except ConfigError as exc:  # a net, a robot config, ...: the first problem says so
        wrong_kind = other_kind(doc.data, "world", file=text)
        if wrong_kind is None:
            raise
        raise ConfigError([wrong_kind, *exc.diagnostics]) from None
    return build_world(model, source=text)
