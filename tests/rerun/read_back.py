#!/usr/bin/env python3
"""Reads a quadlab rerun recording back with rerun's own Python SDK and checks it.

    read_back.py RRD CSV --log-rate HZ --duration S --paths p1,p2,... [--rtol R]
                 [--vehicle CSV,PLOTS_ROOT,WORLD_ROOT ...] [--blueprint-vehicles n0,n1,...]

Checks, each reported on stdout, exit status 1 on the first failing group:

1. `rerun rrd verify RRD` (the CLI shipped in the same rerun-sdk wheel) exits 0.
2. Every entity in --paths exists in the recording.
3. Every scalar series among them (paths under `plots/`) has exactly
   round(HZ * S) + 1 rows on the `sim_time` timeline: one per logged step, both ends included.
4. Every series has one value per line it names (its SeriesLines names) in every row. For
   every CSV column that maps to a line of a series (one entity per plot, one instance per
   line: x, x_ref, x_meas -> plots/position/x [0, 1, 2]; phi, phi_des, phi_meas (psi_ref) ->
   plots/angles/phi [0, 1, 2]; u1..u4 -> plots/control/u*; omegaN, omega_wantedN ->
   plots/rotor_speed [N-1, n+N-1]; voltageN -> plots/voltage [N-1]; wind_x.. -> plots/wind;
   s_phi.. -> plots/surface/attitude, s_x.. -> plots/surface/position; or a column named by
   its entity path, instance 0), the recorded value at each CSV time `t` equals the CSV's
   (relative tolerance --rtol, default 1e-9; CSV times are matched to sim_time in ns). The body
   transform's translation is checked against x, y, z too (f32 in rerun: rtol 1e-6).
5. The file carries a viewer blueprint for application "quadlab".
6. Every entity in --moving (optional) has a `Transform3D` rotation at every logged step, and
   not the same one throughout (an articulated airframe's links).
7. Each --vehicle (a fleet's vehicles 1..N) is checked like CSV in 4 against its own CSV, with
   its series under PLOTS_ROOT (e.g. plots/b) and its body transform at WORLD_ROOT/quad (e.g.
   world/b/quad); CSV itself is vehicle 0's, under plots and world.
8. With --blueprint-vehicles: the blueprint holds, for each named vehicle, a container (tab)
   of that name whose time-series views all have their origin under that vehicle's plots root
   (plots for the first, plots/<name> for the others) and cover its position, angle and
   control series; and one 3D view of /world, which holds every vehicle.
9. With --bodies CSV (a flight's bodies.csv): every body is drawn at the CSV's position and
   attitude at every logged step, and every cable's tension and swing plots and line have a
   row at each step it is attached, the plotted values equal to the CSV's; a released cable's
   line is cleared once, at the first step it is released.
10. Every entity in --sliding (optional) has a Transform3D translation at every logged step,
   and not the same one throughout (a moving obstacle).
11. The blueprint has a view named each of --views and none named one of --no-views.
12. With --trail-segment L: at every logged step, vehicle 0's trail levels (level j: 2^j
   finished segments of L steps, or nothing, as the count of segments' bits say) and head
   draw exactly the CSV's positions up to then; each rotor's thrust arrow is --thrust-scale
   m per newton of the CSV's thrustN long.
13. With --chunks K:E1,E2,…: each entity holds exactly K chunks on sim_time (the file batches).

Uses `rerun.server.Server` + the catalog dataframe reader (rerun-sdk[datafusion]) and
`rerun.experimental.RrdReader` for the blueprint listing. Set up the environment with
tests/rerun/setup_venv.sh.
"""

from __future__ import annotations

import argparse
import csv
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import rerun as rr

TIMELINE = "sim_time"
APPLICATION_ID = "quadlab"


def fail(msg: str) -> None:
    print(f"FAIL: {msg}")
    sys.exit(1)


def ok(msg: str) -> None:
    print(f"ok: {msg}")


def column_series(col: str, plots: str = "plots", n_rotors: int = 4) -> tuple[str, int] | None:
    """The series entity path (no leading slash) and instance a timeseries.csv column
    corresponds to, for the vehicle whose series are under `plots` (see src/telemetry/paths.rs:
    one entity per plot, one instance per line)."""
    if "/" in col:
        return col.strip("/"), 0
    axes, angles = "xyz", ("phi", "theta", "psi")
    if m := re.fullmatch(r"([xyz])(_ref|_meas)?", col):
        return f"{plots}/position/{m[1]}", {None: 0, "_ref": 1, "_meas": 2}[m[2]]
    # The wanted angle is φ_d, θ_d from the position loop and ψ_ref from the reference.
    wanted_angle = {"phi_des": "phi", "theta_des": "theta", "psi_ref": "psi"}
    if col in wanted_angle:
        return f"{plots}/angles/{wanted_angle[col]}", 1
    if m := re.fullmatch(r"(phi|theta|psi)(_meas)?", col):
        return f"{plots}/angles/{m[1]}", 2 if m[2] else 0
    if m := re.fullmatch(r"u([1-4])", col):
        return f"{plots}/control/u{m[1]}", 0
    if m := re.fullmatch(r"omega_?(\d+)", col):
        return f"{plots}/rotor_speed", int(m[1]) - 1
    if m := re.fullmatch(r"omega_wanted(\d+)", col):
        return f"{plots}/rotor_speed", n_rotors + int(m[1]) - 1
    if m := re.fullmatch(r"voltage(\d+)", col):
        return f"{plots}/voltage", int(m[1]) - 1
    if m := re.fullmatch(r"wind_([xyz])", col):
        return f"{plots}/wind", axes.index(m[1])
    if m := re.fullmatch(r"s_(phi|theta|psi)", col):
        return f"{plots}/surface/attitude", angles.index(m[1])
    if m := re.fullmatch(r"s_([xyz])", col):
        return f"{plots}/surface/position", axes.index(m[1])
    return None


def rerun_cli() -> str:
    """The `rerun` executable of this interpreter's environment (not whatever is on PATH)."""
    here = Path(sys.executable).parent / "rerun"
    return str(here) if here.exists() else (shutil.which("rerun") or "rerun")


def verify(rrd: Path) -> None:
    proc = subprocess.run([rerun_cli(), "rrd", "verify", str(rrd)], capture_output=True, text=True)
    tail = (proc.stdout + proc.stderr).strip().splitlines()[-1:] or [""]
    if proc.returncode != 0:
        fail(f"rerun rrd verify exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    ok(f"rerun rrd verify: exit 0 ({tail[0].strip()})")


def scalar_column(entity: str) -> str:
    return f"/{entity}:Scalars:scalars"


def first(cell):
    """A rerun cell is a list (a batch) of values; scalars here are batches of one."""
    if cell is None:
        return None
    try:
        if len(cell) == 0:
            return None
        return cell[0]
    except TypeError:
        return cell


def read_csv(path: Path) -> tuple[list[str], list[dict[str, float]]]:
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        cols = list(reader.fieldnames or [])
        rows = [{k: float(v) for k, v in r.items()} for r in reader]
    if "t" not in cols:
        fail(f"{path} has no 't' column")
    return cols, rows


def close(a: float, b: float, rtol: float) -> bool:
    return math.isclose(a, b, rel_tol=rtol, abs_tol=rtol * 1e-3)


def check_vehicle(ds, present: set[str], csv_path: Path, plots: str, world: str,
                  paths: list[str], expected_rows: int, rtol: float) -> None:
    """Checks 3 and 4 for one vehicle: its series under `plots`, its transform at
    `world`/quad, against its own CSV."""
    label = f"[{plots}] " if plots != "plots" else ""
    cols, rows = read_csv(csv_path)
    n_rotors = sum(1 for c in cols if re.fullmatch(r"omega_?\d+", c))
    mapped = {c: column_series(c, plots, n_rotors) for c in cols if c != "t"}
    absent = {c: m[0] for c, m in mapped.items() if m is not None and m[0] not in present}
    if absent:
        fail(f"{label}CSV columns whose series is not in the recording: {absent}")
    wanted = [p for p in paths if p.startswith(plots + "/")]
    wanted += sorted({m[0] for m in mapped.values() if m is not None} - set(wanted))

    series: dict[str, dict[int, list[float]]] = {}
    lines = 0
    for p in wanted:
        df = ds.filter_contents(f"/{p}").reader(index=TIMELINE).to_pandas()
        col = scalar_column(p)
        if col not in df.columns:
            fail(f"{p} has no Scalars column (columns: {list(df.columns)})")
        df = df[df[col].notna()]
        if len(df) != expected_rows:
            fail(f"{p}: {len(df)} rows on {TIMELINE}, expected {expected_rows}")
        ns = df[TIMELINE].astype("int64")
        if ns.duplicated().any():
            fail(f"{p}: duplicate {TIMELINE} values")
        series[p] = {int(t): [float(x) for x in v] for t, v in zip(ns, df[col])}
        # One instance per named line, in every row: the legend names what is drawn.
        names_col = f"/{p}:SeriesLines:names"
        names = [list(v) for v in df[names_col].dropna()] if names_col in df.columns else []
        counts = {len(v) for v in series[p].values()}
        if not names:
            fail(f"{p}: its lines are not named (no static SeriesLines names)")
        if len(counts) != 1 or counts != {len(names[0])}:
            fail(f"{p}: rows of {sorted(counts)} values for {len(names[0])} named lines")
        lines += counts.pop() if len(counts) == 1 else 0
    ok(f"{label}{len(series)} scalar series ({lines} lines) with {expected_rows} rows each "
       f"on {TIMELINE}")

    checked = 0
    for c, m in mapped.items():
        if m is None:
            continue
        e, k = m
        s = series[e]
        for r in rows:
            t_ns = round(r["t"] * 1e9)
            row = next((s[j] for j in (t_ns, t_ns - 1, t_ns + 1) if j in s), None)
            if row is None or k >= len(row):
                fail(f"{e}[{k}]: no sample at t = {r['t']!r} s (csv column {c})")
            v = row[k]
            if not close(v, r[c], rtol):
                fail(f"{e}[{k}] at t = {r['t']!r}: recorded {v!r}, csv {c} = {r[c]!r}")
            checked += 1
    if checked == 0:
        fail(f"{label}no CSV column maps to a recorded series (columns {cols})")
    unmapped = [c for c, m in mapped.items() if m is None]
    ok(f"{label}{checked} values equal {csv_path.name} over {len(rows)} times "
       f"({len(mapped) - len(unmapped)} columns; not mapped, not compared: {unmapped or 'none'})")

    if {"x", "y", "z"} <= set(cols):
        quad = f"{world}/quad"
        df = ds.filter_contents(f"/{quad}").reader(index=TIMELINE).to_pandas()
        col = f"/{quad}:Transform3D:translation"
        df = df[df[col].notna()]
        if len(df) != expected_rows:
            fail(f"{quad}: {len(df)} transforms, expected {expected_rows}")
        by_t = {int(t): first(v) for t, v in zip(df[TIMELINE].astype("int64"), df[col])}
        for r in rows:
            tr = by_t.get(round(r["t"] * 1e9))
            if tr is None or not all(close(float(a), r[k], 1e-6) for a, k in zip(tr, "xyz")):
                fail(f"{quad} translation at t = {r['t']!r}: {tr} vs csv "
                     f"{[r[k] for k in 'xyz']}")
        ok(f"{quad} translation follows x, y, z of {csv_path.name} at all {len(rows)} times")


def rows_of(ds, entity: str, col: str) -> dict[int, object]:
    """`entity`'s component column `col` (e.g. Transform3D:translation) by sim_time in ns."""
    df = ds.filter_contents(f"/{entity}").reader(index=TIMELINE).to_pandas()
    name = f"/{entity}:{col}"
    if name not in df.columns:
        fail(f"{entity} has no {col} (columns: {list(df.columns)})")
    df = df[df[name].notna()]
    return {int(t): v for t, v in zip(df[TIMELINE].astype("int64"), df[name])}


def at_time(by_t: dict[int, object], t: float):
    t_ns = round(t * 1e9)
    return next((by_t[k] for k in (t_ns, t_ns - 1, t_ns + 1) if k in by_t), None)


def clears(rrd: Path, entity: str) -> list[int]:
    """The sim_time (ns) of every `Clear` logged on `entity`, from the raw chunks (the
    dataframe reader does not show clears as a column)."""
    times = []
    for chunk in rr.experimental.RrdReader(rrd).stream():
        if chunk.entity_path.strip("/") != entity:
            continue
        batch = chunk.to_record_batch()
        if any("Clear" in n for n in batch.schema.names):
            times += [int(t.value) for t in batch.column(TIMELINE).to_pandas()]
    return times


def check_bodies(ds, rrd: Path, csv_path: Path, expected_rows: int, rtol: float) -> None:
    """Check 9: each body of bodies.csv (`<body>.x` …) is drawn at its position and attitude
    at every logged step (f32 in rerun: rtol 1e-6), and each cable (`<cable>.tension_n` …)
    plots its tension and swing at every step it is attached, equal to the CSV; a released
    cable's line is cleared once, at the first step it is released."""
    cols, rows = read_csv(csv_path)
    bodies = [c[:-2] for c in cols if c.endswith(".x") and f"{c[:-2]}.qw" in cols]
    cables = [c[: -len(".tension_n")] for c in cols if c.endswith(".tension_n")]
    if not bodies and not cables:
        fail(f"{csv_path} names no body and no cable (columns {cols[:12]}…)")
    for b in bodies:
        entity = f"world/bodies/{b}"
        moves = rows_of(ds, entity, "Transform3D:translation")
        turns = rows_of(ds, entity, "Transform3D:quaternion")
        if len(moves) != expected_rows or len(turns) != expected_rows:
            fail(f"{entity}: {len(moves)} translations and {len(turns)} rotations, "
                 f"expected {expected_rows}")
        for r in rows:
            p = first(at_time(moves, r["t"]))
            q = first(at_time(turns, r["t"]))
            want = [r[f"{b}.{k}"] for k in "xyz"]
            if p is None or not all(close(float(a), w, 1e-6) for a, w in zip(p, want)):
                fail(f"{entity} at t = {r['t']!r}: drawn at {p}, bodies.csv {want}")
            q_csv = [r[f"{b}.q{k}"] for k in "xyzw"]
            if q is None or abs(sum(float(a) * w for a, w in zip(q, q_csv))) < 1 - 1e-6:
                fail(f"{entity} at t = {r['t']!r}: attitude {q}, bodies.csv {q_csv}")
    for c in cables:
        attached = [r for r in rows if r[f"{c}.released"] == 0]
        for plot, key in ((f"plots/tension/{c}", "tension_n"), (f"plots/swing/{c}", "swing_rad")):
            by_t = rows_of(ds, plot, "Scalars:scalars")
            if len(by_t) != len(attached):
                fail(f"{plot}: {len(by_t)} rows, {len(attached)} records with {c} attached")
            for r in attached:
                v = first(at_time(by_t, r["t"]))
                if v is None or not close(float(v), r[f"{c}.{key}"], rtol):
                    fail(f"{plot} at t = {r['t']!r}: {v}, bodies.csv {r[f'{c}.{key}']}")
        # A clear reads back as an empty batch at its time: count the lines drawn.
        line = [v for v in rows_of(ds, f"world/attachments/{c}", "LineStrips3D:strips").values()
                if first(v) is not None]
        if len(line) != len(attached):
            fail(f"world/attachments/{c}: {len(line)} lines, {len(attached)} attached records")
        released = [r["t"] for r in rows if r[f"{c}.released"] != 0]
        cleared = clears(rrd, f"world/attachments/{c}")
        want = [round(released[0] * 1e9)] if released else []
        if len(cleared) != len(want) or any(abs(a - b) > 1 for a, b in zip(cleared, want)):
            fail(f"world/attachments/{c}: cleared at {cleared} ns, released from {want} ns")
    ok(f"{len(bodies)} bodies drawn and {len(cables)} cables plotted as {csv_path.name} says, "
       f"over {len(rows)} times")


def check_scene(ds, present: set[str], csv_path: Path, world: str, segment_len: int,
                thrust_scale: float) -> None:
    """Check 12: at every record, the trail's levels (each's latest value, the highest first)
    and its head draw exactly the CSV's positions up to then, each strip starting where the one
    before ends; after k finished segments of `segment_len` steps, level j holds 2^j of them
    when bit j of k is set and nothing otherwise, and there are as many levels as k has bits.
    Each rotor's thrust arrow (`thrustN` columns) is `thrust_scale` m per newton long."""
    cols, rows = read_csv(csv_path)
    n = len(rows)
    pos = [[r[k] for k in "xyz"] for r in rows]
    finished = (n - 1) // segment_len

    def points_close(got, want) -> bool:
        return len(got) == len(want) and all(
            all(close(float(a), b, 1e-6) for a, b in zip(p, q)) for p, q in zip(got, want))

    levels = [f"{world}/trail/level_{j:02d}" for j in range(finished.bit_length())]
    drawn_levels = sorted(e for e in present if re.fullmatch(rf"{world}/trail/level_\d+", e))
    if drawn_levels != levels:
        fail(f"{world}/trail: levels {drawn_levels}, want {levels} for {finished} segments")
    by_level = [sorted(rows_of(ds, e, "LineStrips3D:strips").items()) for e in levels]
    heads = sorted(rows_of(ds, f"{world}/trail/head", "LineStrips3D:strips").items())
    # Latest-at by hand: walk the records in time order, each entity's rows beside them.
    cursor, latest = [0] * (len(levels) + 1), [None] * (len(levels) + 1)
    for i, r in enumerate(rows):
        t_ns = round(r["t"] * 1e9)
        for e, entity_rows in enumerate(by_level + [heads]):
            while cursor[e] < len(entity_rows) and entity_rows[cursor[e]][0] <= t_ns + 1:
                latest[e] = entity_rows[cursor[e]][1]
                cursor[e] += 1
        k = i // segment_len
        strips = []
        for j in reversed(range(len(levels))):
            cell = latest[j]
            count = 0 if cell is None else len(cell)
            size = 0 if count == 0 else len(cell[0])
            want = (1 << j) * segment_len + 1 if k >> j & 1 else 0
            if count > 1 or size != want:
                fail(f"{levels[j]} at t = {r['t']!r}: {count} strips of {size} points, want "
                     f"{want} points after {k} segments")
            if size:
                strips.append([[float(a) for a in p] for p in cell[0]])
        head = first(latest[-1])
        strips.append([] if head is None else [[float(a) for a in p] for p in head])
        drawn = strips[0]
        for strip in strips[1:]:
            if not strip or not points_close(strip[:1], drawn[-1:]):
                fail(f"{world}/trail at t = {r['t']!r}: a strip starts at {strip[:1]}, not where "
                     f"the one before ends ({drawn[-1:]})")
            drawn = drawn + strip[1:]
        if not points_close(drawn, pos[:i + 1]):
            fail(f"{world}/trail at t = {r['t']!r}: draws {len(drawn)} points, want the "
                 f"{i + 1} positions flown")
    thrusts = [c for c in cols if re.fullmatch(r"thrust\d+", c)]
    for c in thrusts:
        entity = f"{world}/quad/rotor_{c[len('thrust'):]}/thrust"
        by_t = rows_of(ds, entity, "Arrows3D:vectors")
        for r in rows:
            v = first(at_time(by_t, r["t"]))
            length = math.sqrt(sum(float(a) ** 2 for a in v)) if v is not None else None
            if length is None or not close(length, r[c] * thrust_scale, 1e-5):
                fail(f"{entity} at t = {r['t']!r}: {length} m long, csv {c} = {r[c]} N")
    ok(f"{world}/trail: {finished} segments of {segment_len} steps on {len(levels)} levels and "
       f"the head draw every position flown at all {n} times; {len(thrusts)} thrust arrows "
       f"{thrust_scale} m/N long")


def check_chunks(rrd: Path, entities: list[str], k: int) -> None:
    """Check 13: each of `entities` holds exactly `k` chunks on sim_time: a file-only recording
    sends its buffered columns in equal parts of at most 1000 records, not a chunk per record
    nor all at the end (src/telemetry/rerun.rs, batch_records)."""
    counts = {e: 0 for e in entities}
    for chunk in rr.experimental.RrdReader(rrd).stream():
        e = chunk.entity_path.strip("/")
        if e in counts and TIMELINE in chunk.to_record_batch().schema.names:
            counts[e] += 1
    wrong = {e: n for e, n in counts.items() if n != k}
    if wrong:
        fail(f"chunks on {TIMELINE}, expected {k} each: {wrong}")
    ok(f"{len(entities)} entities, {k} chunk(s) each on {TIMELINE}")


def check_sliding(ds, entity: str, expected_rows: int) -> None:
    """Check 10: `entity` has a Transform3D translation at every logged step, and not the same
    one throughout (a moving obstacle)."""
    moves = rows_of(ds, entity, "Transform3D:translation")
    if len(moves) != expected_rows:
        fail(f"{entity}: {len(moves)} translations over time, expected {expected_rows} "
             "(a static pose hides every pose logged over time)")
    ps = [tuple(float(c) for c in first(v)) for v in moves.values()]
    travel = max(math.dist(p, ps[0]) for p in ps)
    if travel < 1e-3:
        fail(f"{entity}: never moves (at most {travel:.2e} m)")
    ok(f"{entity}: {len(ps)} translations, moving up to {travel:.3f} m from the first")


def blueprint_items(rrd: Path, bp) -> dict[str, dict[str, object]]:
    """Every entity of blueprint store `bp` with the last value of each of its component
    columns (a view's class, name and origin, a container's name and children, a view's
    contents query)."""
    items: dict[str, dict[str, object]] = {}
    for chunk in rr.experimental.RrdReader(rrd).stream(store=bp):
        batch = chunk.to_record_batch()
        entity = chunk.entity_path.strip("/")
        for name in batch.schema.names:
            field = batch.schema.field(name)
            meta = {k.decode(): v.decode() for k, v in (field.metadata or {}).items()}
            component = meta.get("rerun:component") or meta.get("rerun.component") or name
            if component.startswith("rerun.controls") or "row_id" in component.lower():
                continue
            values = [v for v in batch.column(name).to_pylist() if v is not None]
            if values:
                items.setdefault(entity, {})[component.split(":")[-1]] = values[-1]
    return items


def flat(v) -> list:
    """A rerun cell (possibly nested lists/structs) flattened to its scalar leaves."""
    if isinstance(v, dict):
        return [x for item in v.values() for x in flat(item)]
    if isinstance(v, (list, tuple)):
        return [x for item in v for x in flat(item)]
    return [v]


def check_views(rrd: Path, bp, wanted: list[str], unwanted: list[str]) -> None:
    """Check 11: the blueprint has a view of each name in `wanted` and none of `unwanted` (a
    flight without cables gets no swing or tension tab)."""
    items = blueprint_items(rrd, bp)
    names = set()
    for entity, item in items.items():
        if entity.startswith("view/") and entity.count("/") == 1:
            names.update(x for x in flat(item.get("display_name")) if isinstance(x, str))
    missing = [n for n in wanted if n not in names]
    extra = [n for n in unwanted if n in names]
    if missing or extra:
        fail(f"blueprint views {sorted(names)}: missing {missing}, not wanted {extra}")
    ok(f"blueprint: views {wanted or '-'} present, {unwanted or '-'} absent")


def check_blueprint(rrd: Path, bp, vehicles: list[str]) -> None:
    """Check 8: a tab per vehicle holding only that vehicle's time-series views, and a 3D view
    of /world."""
    items = blueprint_items(rrd, bp)

    def text(entity: str, key: str) -> str:
        leaves = [x for x in flat(items.get(entity, {}).get(key)) if isinstance(x, str)]
        return leaves[0] if leaves else ""

    def children(entity: str) -> list[str]:
        # Container contents are entity paths of children (`container/<id>` or `view/<id>`).
        leaves = flat(items.get(entity, {}).get("contents"))
        return [x.strip("/") for x in leaves if isinstance(x, str)]

    def views_below(entity: str) -> list[str]:
        if entity.startswith("view/"):
            return [entity]
        return [v for c in children(entity) for v in views_below(c)]

    def origin(view: str) -> str:
        return text(view, "space_origin").strip("/") or text(view, "origin").strip("/")

    # A view is `view/<id>` (class, name, origin); its contents query is `view/<id>/ViewContents`.
    views = [e for e in items if e.startswith("view/") and e.count("/") == 1]
    spatial = [v for v in views if "3D" in text(v, "class_identifier")]
    if [origin(v) for v in spatial] != ["world"]:
        fail(f"expected one 3D view of /world, found origins {[origin(v) for v in spatial]} "
             f"(blueprint entities: {sorted(items)[:40]})")
    ok("the blueprint has one 3D view, of /world (every vehicle's entities are below it)")
    containers = [e for e in items if e.startswith("container/")]
    for i, name in enumerate(vehicles):
        root = "plots" if i == 0 else f"plots/{name}"
        tabs = [c for c in containers if text(c, "display_name") == name]
        if len(tabs) != 1:
            fail(f"vehicle {name!r}: {len(tabs)} containers named so in the blueprint "
                 f"(names: {sorted({text(c, 'display_name') for c in containers})})")
        series = [v for v in views_below(tabs[0])
                  if "TimeSeries" in text(v, "class_identifier")]
        origins = sorted({origin(v) for v in series})
        own = [o for o in origins if o == root or o.startswith(root + "/")]
        others = [f"plots/{n}" for n in vehicles[1:] if n != name]
        foreign = [o for o in origins
                   if o not in own or any(o == f or o.startswith(f + "/") for f in others)]
        if not series or foreign:
            fail(f"vehicle {name!r}: {len(series)} time-series views, origins {origins}; "
                 f"not its own ({root}): {foreign}")
        queries = " ".join(str(x) for v in series
                           for x in flat(items.get(f"{v}/ViewContents", {}).get("query")))
        needed = [f"/{root}/position/x", f"/{root}/angles/phi", f"/{root}/control/u1"]
        lacking = [q for q in needed if q not in queries]
        if lacking:
            fail(f"vehicle {name!r}: no view shows {lacking}")
        ok(f"vehicle {name!r}: a tab of {len(series)} time-series views, all under /{root}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("rrd", type=Path)
    ap.add_argument("csv", type=Path)
    ap.add_argument("--log-rate", type=float, required=True, help="log rate, Hz")
    ap.add_argument("--duration", type=float, required=True, help="flight duration, s")
    ap.add_argument("--paths", required=True, help="comma-separated entity paths that must exist")
    ap.add_argument("--rtol", type=float, default=1e-9, help="relative tolerance of value checks")
    ap.add_argument("--moving", default="", help="comma-separated entities whose transform must move")
    ap.add_argument("--vehicle", action="append", default=[],
                    help="CSV,PLOTS_ROOT,WORLD_ROOT of one more vehicle of a fleet")
    ap.add_argument("--bodies", type=Path, default=None,
                    help="bodies.csv of the flight: its bodies and cables (check 9)")
    ap.add_argument("--sliding", default="",
                    help="comma-separated entities whose translation must change (check 10)")
    ap.add_argument("--trail-segment", type=int, default=0,
                    help="points per finished trail segment, to check the trail and thrust arrows "
                    "of vehicle 0 against CSV (check 12)")
    ap.add_argument("--thrust-scale", type=float, default=0.05,
                    help="thrust arrow length per newton, m/N (check 12)")
    ap.add_argument("--chunks", default="",
                    help="K:ENTITY,ENTITY,... — each holds exactly K chunks on sim_time (check 13)")
    ap.add_argument("--views", default="",
                    help="comma-separated view names the blueprint must have (check 11)")
    ap.add_argument("--no-views", default="",
                    help="comma-separated view names the blueprint must not have (check 11)")
    ap.add_argument("--blueprint-vehicles", default="",
                    help="comma-separated vehicle names, in index order, each needing its own tab")
    args = ap.parse_args()
    paths = [p.strip().strip("/") for p in args.paths.split(",") if p.strip()]
    expected_rows = round(args.log_rate * args.duration) + 1
    print(f"rerun-sdk {rr.__version__}; {args.rrd}; expecting {expected_rows} rows per series")

    verify(args.rrd)

    vehicles = [(args.csv, "plots", "world")]
    for spec in args.vehicle:
        csv_path, plots, world = (x.strip() for x in spec.split(","))
        vehicles.append((Path(csv_path), plots.strip("/"), world.strip("/")))

    with rr.server.Server(host="127.0.0.1", datasets={"flight": [str(args.rrd)]}) as srv:
        ds = srv.client().get_dataset("flight")
        present = {e.strip("/") for e in ds.schema().entity_paths()}

        missing = [p for p in paths if p not in present]
        if missing:
            fail(f"{len(missing)} entity paths missing: {missing}")
        ok(f"all {len(paths)} entity paths present ({len(present)} in the recording)")

        for csv_path, plots, world in vehicles:
            # Vehicle 0's own series are the ones under plots/ but not under another's root.
            others = [p for _, p, _ in vehicles if p != plots and p.startswith(plots + "/")]
            own = [p for p in paths if not any(p.startswith(o + "/") for o in others)]
            check_vehicle(ds, present, csv_path, plots, world, own, expected_rows, args.rtol)

        for p in [m.strip().strip("/") for m in args.moving.split(",") if m.strip()]:
            col = f"/{p}:Transform3D:quaternion"
            df = ds.filter_contents(f"/{p}").reader(index=TIMELINE).to_pandas()
            if col not in df.columns:
                fail(f"{p}: no Transform3D rotation")
            qs = [tuple(float(c) for c in first(v)) for v in df[col].dropna()]
            if len(qs) != expected_rows:
                fail(f"{p}: {len(qs)} transforms, expected {expected_rows}")
            turn = max(2.0 * math.acos(min(1.0, abs(sum(a * b for a, b in zip(q, qs[0])))))
                       for q in qs)
            if turn < 1e-3:
                fail(f"{p}: its transform never turns (at most {turn:.2e} rad)")
            ok(f"{p}: {len(qs)} transforms, turning up to {turn:.3f} rad from the first")

        if args.chunks:
            k, _, listed = args.chunks.partition(":")
            check_chunks(args.rrd, [e.strip().strip("/") for e in listed.split(",") if e.strip()],
                         int(k))
        if args.trail_segment > 0:
            check_scene(ds, present, args.csv, "world", args.trail_segment, args.thrust_scale)
        if args.bodies is not None:
            check_bodies(ds, args.rrd, args.bodies, expected_rows, args.rtol)
        for p in [m.strip().strip("/") for m in args.sliding.split(",") if m.strip()]:
            check_sliding(ds, p, expected_rows)

    bps = [b for b in rr.experimental.RrdReader(args.rrd).blueprints()
           if b.application_id == APPLICATION_ID]
    if not bps:
        fail(f"no blueprint for application {APPLICATION_ID!r} in {args.rrd}")
    ok(f"blueprint for {APPLICATION_ID!r} travels in the recording")
    split = lambda v: [n.strip() for n in v.split(",") if n.strip()]
    if args.views or args.no_views:
        check_views(args.rrd, bps[0], split(args.views), split(args.no_views))
    names = [n.strip() for n in args.blueprint_vehicles.split(",") if n.strip()]
    if names:
        if len(bps) != 1:
            fail(f"{len(bps)} blueprints for {APPLICATION_ID!r}, expected one")
        check_blueprint(args.rrd, bps[0], names)
    print("PASS")


if __name__ == "__main__":
    main()
