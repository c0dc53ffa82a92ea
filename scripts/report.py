#!/usr/bin/env python3
"""report.py: turns the results.csv of `tilelab --sweep` into Markdown tables in the thesis's
format and hand-written SVG plots (python3 standard library only).

    scripts/report.py results.csv --out-dir docs/results/

Writes into --out-dir:
  <csv name>.md                   one FPS table per scene and tile depth (rows = lights, columns =
                                  renderer x tile size; renderers without tiles get one column),
                                  then the saturation frontier per scene
  fps-vs-lights-<group>.svg       FPS vs lights, one line per renderer (best tile size per point)
  ms-vs-tile-size-<group>.svg     GPU frame ms vs tile size per tiled renderer (most / fewest lights)
  saturation-frontier-<scene>.svg smallest tile depth with zero dropped light references per light
                                  count, one line per tile size
A <group> is a scene and tile depth (plus any other setting the sweep varied).
Exit status: 0 ok, 2 bad input (missing file, not a sweep CSV).
"""
import argparse
import csv
import math
import os
import re
import statistics
import sys
from collections import OrderedDict

# Columns that are measurements or identity, not settings (see app/Sweep.cpp, sweepColumns()).
STAT_COLUMNS = {
    "warmup_frames", "same_as_row", "fps", "visible_lights", "max_tile_lights", "mean_tile_lights", "saturated_tiles",
    "dropped_refs", "upload_bytes", "tile_memory_bytes", "cpu_tiling_threads", "error_mean", "error_max", "error_pixels",
    "gpu", "driver", "build",
}
# Settings that are the axes of a table or never split tables.
TABLE_AXES = {"scene", "tile_depth", "lights", "renderer", "tile_size", "frames"}
REQUIRED = ["renderer", "lights", "tile_size", "tile_depth", "scene", "fps"]
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
          "#7f7f7f", "#bcbd22"]


class InputError(Exception):
    pass


def num(text):
    """The float in a CSV cell, or None when empty / not a number."""
    if text is None or text == "":
        return None
    try:
        v = float(text)
    except ValueError:
        return None
    return None if math.isnan(v) else v


def is_stat(col):
    return col in STAT_COLUMNS or col.endswith("_median") or col.endswith("_p95")


def scene_label(scene):
    """'../shared/assets/sponza/Sponza.gltf' -> 'Sponza'; built-in names stay."""
    base = os.path.basename(scene)
    return os.path.splitext(base)[0] if base else scene


def slug(text):
    return re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-").lower() or "x"


def sort_key(value):
    v = num(value)
    return (0, v, "") if v is not None else (1, 0.0, value)


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def fmt_fps(v):
    if v is None:
        return "–"
    return f"{v:.0f}" if v >= 10 else f"{v:.1f}"


def load(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = reader.fieldnames or []
    except OSError as e:
        raise InputError(f"cannot read '{path}': {e.strerror}")
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise InputError(f"'{path}' is not a tilelab sweep CSV: missing column(s) {', '.join(missing)}")
    if not rows:
        raise InputError(f"'{path}' has no rows")
    return header, rows


class Data:
    def __init__(self, header, rows):
        self.header = header
        self.rows = rows
        settings = [c for c in header if not is_stat(c)]
        distinct = {c: OrderedDict() for c in settings}
        for r in rows:
            for c in settings:
                distinct[c][r[c]] = True
        self.varying = [c for c in settings if len(distinct[c]) > 1]
        self.split = [c for c in self.varying if c not in TABLE_AXES]
        self.renderers = list(OrderedDict((r["renderer"], True) for r in rows))
        self.tiled = {name: any(num(r.get("max_tile_lights")) is not None for r in rows if r["renderer"] == name)
                      for name in self.renderers}
        self.time_col = "gpu_frame_ms_median"
        if not any(num(r.get(self.time_col)) is not None for r in rows):
            self.time_col = "cpu_frame_ms_median"

    def groups(self):
        """(title, slug, rows) per scene x tile depth x other varying settings, in file order."""
        out = OrderedDict()
        for r in self.rows:
            key = (r["scene"], r["tile_depth"]) + tuple(r[c] for c in self.split)
            out.setdefault(key, []).append(r)
        result = []
        for key, rows in out.items():
            extra = ", ".join(f"{c} {v}" for c, v in zip(self.split, key[2:]))
            title = f"{scene_label(key[0])}, tile depth {key[1]}" + (f", {extra}" if extra else "")
            name = slug(f"{scene_label(key[0])}-d{key[1]}" + ("-" + extra if extra else ""))
            result.append((title, name, rows))
        return result


# ------------------------------------------------------------------------------------- Markdown

def fps_table(data, rows):
    sizes = sorted({r["tile_size"] for r in rows}, key=sort_key)
    columns = []   # (label, renderer, tile size or None)
    for name in data.renderers:
        if not any(r["renderer"] == name for r in rows):
            continue
        if data.tiled[name]:
            columns += [(f"{name} {s}", name, s) for s in sizes if any(r["renderer"] == name and r["tile_size"] == s for r in rows)]
        else:
            columns.append((name, name, None))
    lights = sorted({r["lights"] for r in rows}, key=sort_key, reverse=True)
    lines = ["| Lights | " + " | ".join(c[0] for c in columns) + " |",
             "|---:|" + "---:|" * len(columns)]
    any_dropped = False
    for n in lights:
        cells = []
        for _, name, size in columns:
            match = [r for r in rows if r["lights"] == n and r["renderer"] == name and (size is None or r["tile_size"] == size)]
            cell = fmt_fps(median(num(r["fps"]) for r in match))
            if any((num(r.get("dropped_refs")) or 0) > 0 for r in match):
                cell += "*"
                any_dropped = True
            cells.append(cell)
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    if any_dropped:
        lines += ["", "\\* lights were dropped (saturated tiles): the image is missing light."]
    return lines


def frontier(data, scene):
    """{tile_size: {lights: smallest depth with zero dropped refs or None}} over the tiled renderers."""
    rows = [r for r in data.rows if r["scene"] == scene and data.tiled.get(r["renderer"])
            and num(r.get("dropped_refs")) is not None]
    result = OrderedDict()
    for size in sorted({r["tile_size"] for r in rows}, key=sort_key):
        per = OrderedDict()
        for n in sorted({r["lights"] for r in rows}, key=sort_key):
            ok = []
            for d in sorted({r["tile_depth"] for r in rows}, key=sort_key):
                match = [r for r in rows if r["tile_size"] == size and r["lights"] == n and r["tile_depth"] == d]
                if match and all(num(r["dropped_refs"]) == 0 for r in match):
                    ok.append(num(d))
            per[num(n)] = min(ok) if ok else None
        result[num(size)] = per
    return result


def markdown(data, csv_path, groups, frontiers):
    first = data.rows[0]
    out = [f"# Sweep results: {os.path.basename(csv_path)}", "",
           f"GPU: {first.get('gpu', '?')}; driver: {first.get('driver', '?')}; build: {first.get('build', '?')}. "
           f"{first.get('warmup_frames', '?')} warm-up + {first.get('frames', '?')} measured frames per configuration. "
           "Cells are frames per second from the median GPU frame time (higher is better).", ""]
    if data.split:
        out += ["Settings varied besides the table axes: " + ", ".join(data.split) + ".", ""]
    for title, _, rows in groups:
        out += [f"## {title}", ""] + fps_table(data, rows) + [""]
    for scene, fr in frontiers.items():
        if not fr:
            continue
        depths = sorted({r["tile_depth"] for r in data.rows if r["scene"] == scene}, key=sort_key)
        top = depths[-1] if depths else "?"
        lights = sorted({n for per in fr.values() for n in per})
        out += [f"## Saturation frontier: {scene_label(scene)}", "",
                "Smallest tile depth with zero dropped light references (all tiled renderers), "
                f"'> {top}' where even the largest measured depth drops lights.", "",
                "| Lights | " + " | ".join(f"tile {int(s)}" for s in fr) + " |",
                "|---:|" + "---:|" * len(fr)]
        for n in sorted(lights, reverse=True):
            cells = []
            for per in fr.values():
                v = per.get(n, "missing")
                cells.append("–" if v == "missing" else (f"> {top}" if v is None else f"{v:.0f}"))
            out.append(f"| {n:.0f} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------------------------------ SVG

def nice_step(span, count):
    raw = span / max(count, 1)
    mag = 10 ** math.floor(math.log10(raw)) if raw > 0 else 1
    for m in (1, 2, 2.5, 5, 10):
        if raw <= m * mag:
            return m * mag
    return 10 * mag


def linear_ticks(lo, hi, count=6):
    if hi <= lo:
        hi = lo + 1
    step = nice_step(hi - lo, count)
    first, last = math.floor(lo / step + 1e-9), math.ceil(hi / step - 1e-9)
    return [round(k * step, 10) for k in range(first, last + 1)]


def log_ticks(lo, hi):
    ticks = []
    for e in range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1):
        for m in (1, 2, 5):
            v = m * 10 ** e
            if lo * 0.999 <= v <= hi * 1.001:
                ticks.append(v)
    return ticks


def tick_label(v):
    if v >= 1e6 and v % 1e6 == 0:
        return f"{v / 1e6:.0f}M"
    if v >= 1e4 and v % 1e3 == 0:
        return f"{v / 1e3:.0f}k"
    if v == int(v):
        return f"{int(v)}"
    return f"{v:g}"


def esc(text):
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


class Axis:
    def __init__(self, values, log=False, ticks=None, zero=False):
        values = [v for v in values if v is not None and (v > 0 or not log)]
        if not values:
            values = [1.0]
        lo, hi = min(values), max(values)
        if zero and not log:
            lo = min(lo, 0.0)
        self.log = log
        if log:
            if hi <= lo:
                lo, hi = lo / 2, hi * 2
            self.ticks = ticks or log_ticks(lo, hi)
            self.lo, self.hi = math.log(lo), math.log(hi)
        else:
            self.ticks = ticks or linear_ticks(lo, hi)
            self.lo, self.hi = min(self.ticks[0], lo), max(self.ticks[-1], hi)
        if self.hi <= self.lo:
            self.hi = self.lo + 1

    def frac(self, v):
        t = math.log(v) if self.log else v
        return (t - self.lo) / (self.hi - self.lo)


def svg_plot(path, title, xlabel, ylabel, series, xaxis, yaxis):
    """series: [(label, [(x, y)], dashed)]; writes a self-contained SVG."""
    W, H = 880, 440
    L, R, T, B = 70, 590, 40, 380   # plot area; the legend goes right of R
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
           'font-family="Helvetica, Arial, sans-serif" font-size="12">',
           f'<rect x="0" y="0" width="{W}" height="{H}" fill="white"/>',
           f'<text x="{(L + R) / 2}" y="22" text-anchor="middle" font-size="15" font-weight="bold">{esc(title)}</text>']

    def px(x):
        return L + xaxis.frac(x) * (R - L)

    def py(y):
        return B - yaxis.frac(y) * (B - T)

    for t in yaxis.ticks:
        if yaxis.lo - 1e-9 <= (math.log(t) if yaxis.log else t) <= yaxis.hi + 1e-9:
            y = py(t)
            out.append(f'<line x1="{L}" y1="{y:.1f}" x2="{R}" y2="{y:.1f}" stroke="#e6e6e6"/>')
            out.append(f'<line x1="{L - 5}" y1="{y:.1f}" x2="{L}" y2="{y:.1f}" stroke="black"/>')
            out.append(f'<text x="{L - 8}" y="{y + 4:.1f}" text-anchor="end">{esc(tick_label(t))}</text>')
    for t in xaxis.ticks:
        if xaxis.lo - 1e-9 <= (math.log(t) if xaxis.log else t) <= xaxis.hi + 1e-9:
            x = px(t)
            out.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{B}" stroke="#f0f0f0"/>')
            out.append(f'<line x1="{x:.1f}" y1="{B}" x2="{x:.1f}" y2="{B + 5}" stroke="black"/>')
            out.append(f'<text x="{x:.1f}" y="{B + 18}" text-anchor="middle">{esc(tick_label(t))}</text>')
    out.append(f'<line x1="{L}" y1="{B}" x2="{R}" y2="{B}" stroke="black"/>')
    out.append(f'<line x1="{L}" y1="{T}" x2="{L}" y2="{B}" stroke="black"/>')
    out.append(f'<text x="{(L + R) / 2}" y="{B + 42}" text-anchor="middle">{esc(xlabel)}</text>')
    out.append(f'<text x="18" y="{(T + B) / 2}" text-anchor="middle" transform="rotate(-90 18 {(T + B) / 2})">{esc(ylabel)}</text>')
    for i, (label, points, dashed) in enumerate(series):
        color = COLORS[i % len(COLORS)]
        pts = [(px(x), py(y)) for x, y in sorted(points) if x is not None and y is not None
               and (x > 0 or not xaxis.log) and (y > 0 or not yaxis.log)]
        if not pts:
            continue
        dash = ' stroke-dasharray="6 4"' if dashed else ""
        if len(pts) > 1:
            d = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
            out.append(f'<polyline points="{d}" fill="none" stroke="{color}" stroke-width="2"{dash}/>')
        for x, y in pts:
            out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3.5" fill="{color}"/>')
        ly = T + 10 + 20 * i
        out.append(f'<line x1="{R + 15}" y1="{ly}" x2="{R + 40}" y2="{ly}" stroke="{color}" stroke-width="2"{dash}/>')
        out.append(f'<circle cx="{R + 27.5}" cy="{ly}" r="3.5" fill="{color}"/>')
        out.append(f'<text x="{R + 46}" y="{ly + 4}">{esc(label)}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def discrete_ticks(values):
    values = sorted({v for v in values if v is not None})
    return values if 0 < len(values) <= 12 else None


def fps_vs_lights(data, title, rows, path):
    series = []
    for name in data.renderers:
        pts = []
        for n in sorted({r["lights"] for r in rows}, key=sort_key):
            fps = [num(r["fps"]) for r in rows if r["renderer"] == name and r["lights"] == n]
            fps = [v for v in fps if v is not None]
            if fps:
                pts.append((num(n), max(fps)))
        if pts:
            series.append((name + (" (best tile size)" if data.tiled[name] else ""), pts, False))
    xs = [p[0] for s in series for p in s[1]]
    ys = [p[1] for s in series for p in s[1]]
    if not xs:
        return False
    xlog = min(xs) > 0 and max(xs) / min(xs) > 20
    ylog = min(ys) > 0 and max(ys) / min(ys) > 200
    svg_plot(path, f"FPS vs lights: {title}", "lights" + (" (log)" if xlog else ""), "frames per second" + (" (log)" if ylog else ""),
             series, Axis(xs, log=xlog, ticks=discrete_ticks(xs)), Axis(ys, log=ylog, zero=not ylog))
    return True


def ms_vs_tile_size(data, title, rows, path):
    col = data.time_col
    counts = sorted({num(r["lights"]) for r in rows if num(r["lights"]) is not None})
    if not counts:
        return False
    picks = [counts[-1]] + ([counts[0]] if counts[0] != counts[-1] else [])
    series = []
    for name in data.renderers:
        if not data.tiled[name]:
            continue
        for k, n in enumerate(picks):
            pts = []
            for s in sorted({r["tile_size"] for r in rows}, key=sort_key):
                v = median(num(r.get(col)) for r in rows if r["renderer"] == name and num(r["lights"]) == n and r["tile_size"] == s)
                if v is not None:
                    pts.append((num(s), v))
            if pts:
                series.append((f"{name}, {n:.0f} lights", pts, k > 0))
    xs = [p[0] for s in series for p in s[1]]
    ys = [p[1] for s in series for p in s[1]]
    if not xs:
        return False
    what = "GPU" if col.startswith("gpu") else "CPU"
    svg_plot(path, f"{what} frame time vs tile size: {title}", "tile size (pixels, log2)", f"{what} frame ms (median)",
             series, Axis(xs, log=True, ticks=discrete_ticks(xs)), Axis(ys, zero=True))
    return True


def frontier_plot(scene, fr, path):
    series = []
    for size, per in fr.items():
        pts = [(n, d) for n, d in per.items() if d is not None]
        if pts:
            series.append((f"tile {size:.0f} px", pts, False))
    xs = [p[0] for s in series for p in s[1]]
    ys = [p[1] for s in series for p in s[1]]
    if not xs:
        return False
    xlog = min(xs) > 0 and max(xs) / min(xs) > 20
    svg_plot(path, f"Saturation frontier: {scene_label(scene)}", "lights" + (" (log)" if xlog else ""),
             "smallest tile depth without dropped lights", series,
             Axis(xs, log=xlog, ticks=discrete_ticks(xs)), Axis(ys, log=True, ticks=discrete_ticks(ys)))
    return True


def main(argv):
    p = argparse.ArgumentParser(description="Markdown tables and SVG plots from a tilelab sweep CSV.")
    p.add_argument("csv", help="results.csv written by tilelab --sweep")
    p.add_argument("--out-dir", default="docs/results", help="where the .md and .svg files go (created)")
    args = p.parse_args(argv)
    try:
        header, rows = load(args.csv)
    except InputError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 2
    data = Data(header, rows)
    try:
        os.makedirs(args.out_dir, exist_ok=True)
    except OSError as e:
        print(f"report.py: cannot create '{args.out_dir}': {e.strerror}", file=sys.stderr)
        return 2
    groups = data.groups()
    scenes = list(OrderedDict((r["scene"], True) for r in rows))
    frontiers = OrderedDict((s, frontier(data, s)) for s in scenes)
    written = []
    md_path = os.path.join(args.out_dir, os.path.splitext(os.path.basename(args.csv))[0] + ".md")
    try:
        with open(md_path, "w") as f:
            f.write(markdown(data, args.csv, groups, frontiers))
        written.append(md_path)
        for title, name, grows in groups:
            path = os.path.join(args.out_dir, f"fps-vs-lights-{name}.svg")
            if fps_vs_lights(data, title, grows, path):
                written.append(path)
            path = os.path.join(args.out_dir, f"ms-vs-tile-size-{name}.svg")
            if ms_vs_tile_size(data, title, grows, path):
                written.append(path)
        for scene, fr in frontiers.items():
            path = os.path.join(args.out_dir, f"saturation-frontier-{slug(scene_label(scene))}.svg")
            if fr and frontier_plot(scene, fr, path):
                written.append(path)
    except OSError as e:
        print(f"report.py: cannot write in '{args.out_dir}': {e.strerror}", file=sys.stderr)
        return 2
    for w in written:
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
