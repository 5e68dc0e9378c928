"""``smartloc bench lem-demo``: does LEM seeding halve the time to absolute localization?

Issue 8's bar: "With LEM seeding, the time to absolute localization in office_floor is at
least halved against MCL started over the whole map, on the same seeds." For every seed the
office-floor demo (:data:`smartloc.demo.DEMO_WORLDS`, or ``--config``/``--scenario``) runs
twice in the same simulated world (the same simulator seed, so the same start pose, people and
sensor noise):

- **lem** — the config as it is: ``nets/lem_then_mcl.yaml``, the ``lem`` localizer and
  ``lem_monitor`` locate the subdivision and the ``seed`` behaviour seeds MCL inside it;
- **global** — the same config without the LEM stage (:func:`without_lem_stage`: the net
  ``smart_localization``, no ``lem`` localizer, no ``lem_monitor``, no ``seed`` behaviour), so
  MCL starts with the same samples over the whole map's free space, the same sample counts
  and the same sensor model; only the seeding differs.

The time to absolute localization is the first cycle publishing a *right* absolute pose
(``pose_source: localizer`` within the scenario's ``judge.tolerance_m`` of the truth; the
story's ``start.first_right_absolute``); a run that never gets one counts as the run's length
(a censored value, flagged). The bar holds when the median over the seeds with LEM is at most
half the median without (``ratio <= 0.5``); the result also gives how often the located and
the seeded subdivision were right, and the wrong absolute poses of both variants.
Wall-clock seconds are measured on whatever load the machine has (see the envelope).
"""

from __future__ import annotations

import copy
import shutil
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import yaml

from smartloc.bench._options import demo_seed_options
from smartloc.bench._timing import result_envelope
from smartloc.cli._common import (
    EXIT_CHECK_FAILED,
    emit_json,
    err_console,
    format_option,
    out_console,
)

__all__ = [
    "BAR_RATIO",
    "LEM_BEHAVIOURS",
    "LEM_LOCALIZERS",
    "LEM_MONITORS",
    "command",
    "judge_pairs",
    "lem_right_from",
    "run_lem_demo_bench",
    "seeding_line",
    "with_prebuilt_lemset",
    "without_lem_stage",
]

#: The bar: the median time with LEM seeding at most this share of the median without.
BAR_RATIO = 0.5

#: Plugins that make up the LEM stage of a robot config (removed for the global run).
LEM_LOCALIZERS = ("lem",)
LEM_MONITORS = ("lem_monitor",)
LEM_BEHAVIOURS = ("seed",)


def _derive(path: Path, registry: Any, edit: Callable[[dict[str, Any]], str]) -> Any:
    """Resolve a changed copy of a config file (relative paths still resolve beside it)."""
    from smartloc.errors import ConfigError
    from smartloc.runtime.config import resolve_config
    from smartloc.yamlfile import load_yaml

    doc = load_yaml(path, error_cls=ConfigError)
    data = copy.deepcopy(dict(doc.data))
    label = edit(data)
    text = yaml.safe_dump(data, sort_keys=False)
    derived = load_yaml(text, filename=f"{path} ({label})", error_cls=ConfigError)
    return resolve_config(derived, registry, path=path)


def without_lem_stage(config: str | Path, registry: Any, net: str = "smart_localization") -> Any:
    """The robot config without its LEM stage: MCL started over the whole map.

    Removes the ``lem`` localizers, the ``lem_monitor`` monitors and the ``seed`` behaviours
    and runs ``net`` instead of the config's; everything else (the source, MCL's options, the
    other monitors and behaviours, the seed) is kept. Relative paths still resolve against the
    config's folder.

    Args:
        config: A robot config file with a LEM stage.
        registry: The plugins (:func:`smartloc.registry.build_registry`).
        net: The net of the global run (a shipped net name or a path).

    Returns:
        The resolved :class:`~smartloc.runtime.LoadedConfig`.

    Raises:
        ConfigError: The config is invalid, or has no LEM stage to remove.
    """
    from smartloc.errors import ConfigError

    path = Path(config)

    def edit(data: dict[str, Any]) -> str:
        before = sum(len(data.get(k) or []) for k in ("localizers", "monitors", "behaviours"))
        for key, plugins in (
            ("localizers", LEM_LOCALIZERS),
            ("monitors", LEM_MONITORS),
            ("behaviours", LEM_BEHAVIOURS),
        ):
            parts = list(data.get(key) or [])
            data[key] = [
                p for p in parts if not (isinstance(p, dict) and p.get("plugin") in plugins)
            ]
        if sum(len(data[k]) for k in ("localizers", "monitors", "behaviours")) == before:
            raise ConfigError.single(
                "the config has no LEM stage (no lem localizer, lem_monitor or seed behaviour)",
                file=str(path),
                hint="give the office-floor demo's config (smartloc/demo/office_floor.robot.yaml)",
            )
        data["net"] = net
        return "without the LEM stage"

    return _derive(path, registry, edit)


def with_prebuilt_lemset(config: str | Path, registry: Any, folder: Path) -> Any:
    """The robot config with every ``lem`` localizer's ``world`` LEM set built once, into a file.

    A ``lem`` localizer with ``world:`` gets its LEM set at start-up (from the LEM set cache,
    else built: seconds with per-viewpoint templates); a benchmark running the config many
    times gets it here once, through the same cache (:mod:`smartloc_lem.cache`, with the
    localizer's own ``cache``/``cache_dir``), puts a copy in ``folder`` and points the
    localizer's ``lemset`` at the copy, which is the same LEM set (the same builder and seed).
    With the cache warm nothing is built; a cache miss builds once and fills the cache.

    Args:
        config: A robot config file.
        registry: The plugins.
        folder: Where to write the LEM set files (e.g. a temporary folder).

    Returns:
        The resolved :class:`~smartloc.runtime.LoadedConfig`.
    """
    from pydantic import ValidationError

    from smartloc_lem.cache import cached_world_lemset, resolve_cache_dir
    from smartloc_lem.lemset import LemOptions, save_lemset
    from smartloc_lem.localizer import LemLocalizerOptions

    path = Path(config)

    def edit(data: dict[str, Any]) -> str:
        for i, part in enumerate(data.get("localizers") or []):
            if not isinstance(part, dict) or part.get("plugin") not in LEM_LOCALIZERS:
                continue
            options = dict(part.get("options") or {})
            try:
                own = LemLocalizerOptions.model_validate(options)
            except ValidationError:
                continue  # left as it is: resolving the config reports it with its location
            if own.world is None:
                continue
            cache_dir = resolve_cache_dir(own.cache, own.cache_dir, path.parent)
            built_with = own.world_lem_options()
            got = cached_world_lemset(
                own.world,
                own.build_seed,
                path.parent,
                cache_dir,
                None if built_with == LemOptions() else built_with,
            )
            file = folder / f"lemset_{i}.npz"
            if got.path is not None:
                shutil.copyfile(got.path, file)
            else:
                save_lemset(got.lemset, file)
            for key in ("world", "build_seed", "view_mounts", "view_headings"):
                options.pop(key, None)  # the file holds the set they describe
            options["lemset"] = str(file.resolve())
            part["options"] = options
        return "LEM sets prebuilt"

    return _derive(path, registry, edit)


def lem_right_from(records: Any, subdivisions: Any) -> dict[str, Any]:
    """When LEM's best subdivision held the robot, up to the first ``LocSucc``.

    Where the time to absolute localization goes on the LEM side: the earliest cycle a
    locate rule could have seeded the right subdivision and kept it. Only cycles after LEM's
    first matching step count (``lem_stable_cycles`` of at least 1).

    Args:
        records: The run's cycle records (JSON form).
        subdivisions: ``(id, (K, 2) polygon)`` of the world's subdivisions, in the LEM set's
            order (``lem_best`` indexes them).

    Returns:
        ``first_step`` (cycle of LEM's first step), ``right_at_first_step``, and
        ``right_from``: the first cycle of the streak of right best subdivisions that lasts
        until the first ``LocSucc`` (or the run's end); ``None`` when the last step before it
        was wrong.
    """
    from smartloc.demo.story import LemContext

    context = LemContext(subdivisions=tuple(subdivisions), seedings=())
    ids = [sid for sid, _ in subdivisions]
    first_step: int | None = None
    right_first: bool | None = None
    right_from: int | None = None
    for r in records:
        if r.get("kind", "cycle") != "cycle":
            continue
        if "LocSucc" in r.get("events", ()):
            break
        figures = r.get("figures") or {}
        if float(figures.get("lem_stable_cycles", 0.0)) < 1.0 or "lem_best" not in figures:
            continue
        j = int(figures["lem_best"])
        right = 0 <= j < len(ids) and ids[j] == context.holding(r)
        if first_step is None:
            first_step, right_first = int(r["cycle"]), right
        if not right:
            right_from = None
        elif right_from is None:
            right_from = int(r["cycle"])
    return {"first_step": first_step, "right_at_first_step": right_first, "right_from": right_from}


def _median(values: list[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def seeding_line(bar: dict[str, Any]) -> str:
    """The text line on located and seeded subdivisions of a judged bar (:func:`judge_pairs`).

    The seeded parts are named only when some run seeded (their median is None otherwise).
    """
    parts = (
        ""
        if bar["median_seeded_parts"] is None
        else f" (the seeded parts, a median {bar['median_seeded_parts']} subdivisions, held the"
        f" robot in {bar['seeded_parts_right']})"
    )
    return (
        f"located right {bar['located_right']} of {bar['located']}, seeded right"
        f" {bar['seeded_right']} of {bar['seeded']}{parts}; wrong absolute poses"
        f" {bar['wrong_absolute_lem']} with LEM, {bar['wrong_absolute_global']} without"
    )


def judge_pairs(pairs: list[dict[str, Any]]) -> dict[str, Any]:
    """Medians, ratio and bar over per-seed pairs (as :func:`run_lem_demo_bench` collects).

    Args:
        pairs: One mapping per seed with ``lem`` and ``global`` mappings holding
            ``time_to_absolute`` (cycles; censored runs carry the run's length), ``censored``
            and ``wrong_absolute``, and ``lem`` also ``located_right`` and ``seeded_right``
            (``None``: not located / not seeded).

    Returns:
        ``{"median_lem", "median_global", "ratio", "required_ratio", "ok", ...}``.
    """
    lem = [float(p["lem"]["time_to_absolute"]) for p in pairs]
    glob = [float(p["global"]["time_to_absolute"]) for p in pairs]
    m_lem, m_glob = _median(lem), _median(glob)
    ratio = None if m_lem is None or not m_glob else round(m_lem / m_glob, 3)
    located = [p["lem"]["located_right"] for p in pairs if p["lem"]["located_right"] is not None]
    judged = [(p, p["lem"]["lem_best"]) for p in pairs if "lem_best" in p["lem"]]
    right_from = [best["right_from"] for _, best in judged]
    seeded = [p["lem"]["seeded_right"] for p in pairs if p["lem"]["seeded_right"] is not None]
    in_parts = [p["lem"].get("seeded_parts_right") for p in pairs]
    return {
        "seeds": len(pairs),
        "median_lem": m_lem,
        "median_global": m_glob,
        "ratio": ratio,
        "required_ratio": BAR_RATIO,
        "ok": ratio is not None and ratio <= BAR_RATIO,
        "lem_faster": sum(a < b for a, b in zip(lem, glob, strict=True)),
        "lem_slower": sum(a > b for a, b in zip(lem, glob, strict=True)),
        "never_lem": sum(p["lem"]["censored"] for p in pairs),
        "never_global": sum(p["global"]["censored"] for p in pairs),
        "located": len(located),
        "located_right": sum(located),
        "seeded": len(seeded),
        "seeded_right": sum(seeded),
        "seeded_parts_right": sum(bool(x) for x in in_parts),
        "median_seeded_parts": _median(
            [float(len(p["lem"]["seeded_parts"])) for p in pairs if p["lem"].get("seeded_parts")]
        ),
        "wrong_absolute_lem": sum(p["lem"]["wrong_absolute"] for p in pairs),
        "wrong_absolute_global": sum(p["global"]["wrong_absolute"] for p in pairs),
        "lem_right_at_first_step": sum(bool(best["right_at_first_step"]) for _, best in judged),
        "median_lem_right_from": _median([float(c) for c in right_from if c is not None]),
        "lem_right_before_global": sum(
            best["right_from"] is not None
            and best["right_from"] < float(p["global"]["time_to_absolute"])
            for p, best in judged
        ),
    }


def _variant(result: Any, seconds: float) -> dict[str, Any]:
    story = result.story
    first = story.start.first_right_absolute
    row: dict[str, Any] = {
        "time_to_absolute": story.cycles if first is None else first,
        "censored": first is None,
        "first_right_absolute": first,
        "first_locsucc": story.start.first_locsucc,
        "first_absolute": story.start.first_absolute,
        "wrong_absolute": story.wrong_absolute,
        "wrong_absolute_before_right": sum(
            r["pose_source"] == "localizer" and (first is None or int(r["cycle"]) < first)
            for r in result.records
        ),
        "seconds": round(seconds, 3),
    }
    if story.lem is not None:
        lem = story.lem
        row.update(
            located_at=lem.located,
            located_region=lem.located_region,
            located_truth=lem.located_truth,
            located_right=lem.located_right,
            seeded_at=lem.seeded,
            seeded_region=lem.seeded_region,
            seeded_truth=lem.seeded_truth,
            seeded_right=lem.seeded_right,
            locsucc_after_seeding=lem.locsucc_after_seeding,
        )
    return row


def run_lem_demo_bench(
    seeds: int,
    first: int,
    config: Path | None = None,
    scenario: Path | None = None,
    duration_s: float | None = None,
    on_seed: Callable[[dict[str, Any]], None] | None = None,
    baseline_config: Path | None = None,
) -> dict[str, Any]:
    """Run the office-floor demo with and without LEM seeding for each seed.

    Args:
        seeds: How many seeds.
        first: The first seed.
        config: Robot config with a LEM stage (default: the office floor's bundled one).
        scenario: Scenario (default: the office floor's bundled one).
        duration_s: Run only this many simulated seconds (default: the scenario's).
        on_seed: Called with each seed's pair (progress).
        baseline_config: The global run's robot config, without its LEM stage (default:
            ``config``'s). With another file the two variants differ in more than the LEM
            stage (e.g. MCL's sample count); the result says so in ``params`` and ``notes``.

    Returns:
        The JSON-ready benchmark result (``results.bar.ok`` says whether the bar holds).

    Raises:
        ConfigError: A file is invalid, or the config has no LEM stage.
    """
    from smartloc.demo.run import bundled_config_path, bundled_scenario_path
    from smartloc.registry import build_registry

    registry = build_registry()
    config_path = config if config is not None else bundled_config_path("office_floor")
    scenario_path = scenario if scenario is not None else bundled_scenario_path("office_floor")
    baseline = without_lem_stage(
        baseline_config if baseline_config is not None else config_path, registry
    )
    pairs: list[dict[str, Any]] = []
    t_all = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="smartloc-lem-demo-") as tmp:
        with_lem = with_prebuilt_lemset(config_path, registry, Path(tmp))
        build_s = time.perf_counter() - t_all
        for seed in range(first, first + seeds):
            pairs.append(_pair(with_lem, baseline, scenario_path, seed, duration_s, registry))
            if on_seed is not None:
                on_seed(pairs[-1])
    total = time.perf_counter() - t_all
    return result_envelope(
        "lem-demo",
        {
            "pairs": pairs,
            "bar": judge_pairs(pairs),
            "seconds": round(total, 3),
            "lemset_build_seconds": round(build_s, 3),
        },
        params={
            "seeds": seeds,
            "first": first,
            "config": str(config) if config else "bundled office_floor",
            "scenario": str(scenario) if scenario else "bundled office_floor",
            "duration_s": duration_s,
            "baseline_config": str(baseline_config) if baseline_config else "config",
            "global_samples": {
                "lem": _global_samples(with_lem),
                "global": _global_samples(baseline),
            },
        },
        notes=[
            *(
                [
                    f"the global run's config is {baseline_config} without its LEM stage, not"
                    " the LEM run's: the variants differ in more than the LEM stage"
                ]
                if baseline_config is not None
                else []
            ),
            "bar (issue 8): median cycles to the first right absolute pose with LEM seeding <="
            " 0.5 x the median with MCL started over the whole map, on the same seeds",
            "a run without a right absolute pose counts as its length (censored)",
            "wall-clock seconds on a shared machine; see the envelope's load average",
        ],
    )


def _pair(
    with_lem: Any,
    baseline: Any,
    scenario: Path,
    seed: int,
    duration_s: float | None,
    registry: Any,
) -> dict[str, Any]:
    from smartloc.demo import prepare_demo, run_demo

    lem_demo = prepare_demo(with_lem, scenario, seed=seed, registry=registry)
    glob_demo = prepare_demo(
        baseline, scenario, seed=seed, sim_seed=lem_demo.sim_seed, registry=registry
    )
    row: dict[str, Any] = {
        "seed": seed,
        "sim_seed": lem_demo.sim_seed,
        "start": list(lem_demo.start),
    }
    for name, demo in (("lem", lem_demo), ("global", glob_demo)):
        if duration_s is not None:
            demo.cycles = max(1, min(demo.cycles, round(duration_s * _rate(demo))))
        t0 = time.perf_counter()
        result = run_demo(demo)
        row[name] = _variant(result, time.perf_counter() - t0)
        row["cycles"] = result.story.cycles
        if name == "lem":
            cells = tuple((c.id, c.polygon) for c in demo.world.cells)
            row[name]["lem_best"] = lem_right_from(result.records, cells)
            row[name].update(_seeded_parts(demo, row[name].get("seeded_truth")))
    return row


def _global_samples(loaded: Any) -> int | None:
    """The first sample-based localizer's ``global_samples`` (MCL's), if any."""
    for part in loaded.localizers:
        count = getattr(part.options, "global_samples", None)
        if count is not None:
            return int(count)
    return None


def _seeded_parts(demo: Any, truth: str | None) -> dict[str, Any]:
    """The first seeding's region parts and whether they held the robot's subdivision.

    A plain region is its own one part; LEM's ``region: posterior`` has several (``None``
    values: no seeding).
    """
    from smartloc_behaviours import SeedBehaviour

    for part, _ in demo.runtime.behaviours:
        if isinstance(part.obj, SeedBehaviour) and part.obj.seeded_parts:
            parts = list(part.obj.seeded_parts[0])
            return {"seeded_parts": parts, "seeded_parts_right": truth in parts}
    return {"seeded_parts": None, "seeded_parts_right": None}


def _rate(demo: Any) -> float:
    opts = demo.loaded.source.options
    return float(opts.sim.laser.rate_hz)


@click.command()
@demo_seed_options(
    seeds_help="How many seeds to run (each twice: with and without LEM).",
    config_help="Robot config with a LEM stage (default: the office-floor demo's).",
    scenario_help="Scenario file (default: the office-floor demo's).",
)
@click.option("--duration", "duration_s", type=click.FloatRange(min=0.1),
              help="Simulated seconds per run (default: the scenario's).")  # fmt: skip
@click.option("--baseline-config", type=click.Path(path_type=Path, dir_okay=False),
              help="Robot config of the global run, its LEM stage removed (default: the LEM"
                   " run's config; another one makes the variants differ in more than the LEM"
                   " stage, and the result says so).")  # fmt: skip
@format_option
@click.pass_context
def command(
    ctx: click.Context,
    seeds: int,
    first: int,
    config: Path | None,
    scenario: Path | None,
    duration_s: float | None,
    baseline_config: Path | None,
    fmt: str,
) -> None:
    """LEM seeding against MCL over the whole map, same seeds (exit 1 when the bar fails).

    The bar: median cycles to the first right absolute pose with LEM seeding at most half
    the median without it.

    \b
    Examples:
      smartloc bench lem-demo --seeds 20 --format json > lem_demo.json
      smartloc bench lem-demo --seeds 2 --duration 10
      smartloc bench lem-demo --config lem.yaml --baseline-config mcl_best.yaml
    """
    err = err_console()

    def progress(row: dict[str, Any]) -> None:
        if fmt == "text":
            a, b = row["lem"], row["global"]
            mark = {None: "-", True: "right", False: "wrong"}
            err.print(
                f"seed {row['seed']}: with LEM {a['time_to_absolute']}"
                f"{'+' if a['censored'] else ''} cycles (seeded {mark[a.get('seeded_right')]}),"
                f" global {b['time_to_absolute']}{'+' if b['censored'] else ''} cycles"
            )

    result = run_lem_demo_bench(
        seeds,
        first,
        config,
        scenario,
        duration_s,
        on_seed=progress,
        baseline_config=baseline_config,
    )
    bar = result["results"]["bar"]
    if fmt == "json":
        emit_json(result)
    else:
        console = out_console()
        mark = "[green]ok[/]" if bar["ok"] else "[red]FAIL[/]"
        console.print(
            f"median cycles to a right absolute pose: {bar['median_lem']} with LEM seeding,"
            f" {bar['median_global']} without; ratio {bar['ratio']} (bar <= {BAR_RATIO})"
            f" {mark}",
            markup=True,
        )
        console.print(seeding_line(bar))
        console.print(
            f"LEM's best subdivision right at its first step in {bar['lem_right_at_first_step']}"
            f" of {bar['seeds']}; right for good (until the first LocSucc) from a median cycle"
            f" {bar['median_lem_right_from']}, before the run without LEM localized in"
            f" {bar['lem_right_before_global']}"
        )
        if baseline_config is not None:
            console.print(
                f"the run without LEM used {baseline_config} (its LEM stage removed): the"
                " variants differ in more than the LEM stage"
            )
        console.print(f"{2 * bar['seeds']} runs in {result['results']['seconds']:.1f} s")
    if not bar["ok"]:
        ctx.exit(EXIT_CHECK_FAILED)
