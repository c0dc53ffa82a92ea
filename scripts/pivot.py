#!/usr/bin/env python3
"""Pivot a tilelab sweep CSV into a Markdown table (standard library only).

Usage: scripts/pivot.py CSV --rows KEY[,KEY...] --cols KEY --value COLUMN [--where KEY=V[,V]]...
                        [--digits 3] [--ratio COLVALUE_A/COLVALUE_B]
Example (docs/RESULTS.md): frame time per renderer at 2000 lights, MSAA 1 and 4:
  scripts/pivot.py renderers.csv --rows scene,msaa,transparency --cols renderer \
      --value gpu_frame_ms_median --where lights=2000 --ratio deferred/clustered
Cells are the value of the one row matching (rows, col); several matches: their median; a
missing value is blank. --ratio A/B adds a column value(A) / value(B).
"""
import argparse, csv, statistics, sys


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("csv")
    p.add_argument("--rows", required=True)
    p.add_argument("--cols", required=True)
    p.add_argument("--value", required=True)
    p.add_argument("--where", action="append", default=[])
    p.add_argument("--digits", type=int, default=3)
    p.add_argument("--ratio", action="append", default=[])
    a = p.parse_args(argv)
    rows = list(csv.DictReader(open(a.csv)))
    for w in a.where:
        k, v = w.split("=", 1)
        allowed = set(v.split(","))
        rows = [r for r in rows if r.get(k) in allowed]
    rkeys = a.rows.split(",")
    order_r, order_c, cells = [], [], {}
    for r in rows:
        rk = tuple(r[k] for k in rkeys)
        ck = r[a.cols]
        if rk not in order_r:
            order_r.append(rk)
        if ck not in order_c:
            order_c.append(ck)
        if r.get(a.value):
            cells.setdefault((rk, ck), []).append(float(r[a.value]))
    val = lambda rk, ck: statistics.median(cells[(rk, ck)]) if (rk, ck) in cells else None
    fmt = lambda v: "" if v is None else f"{v:.{a.digits}f}"
    head = rkeys + order_c + [f"{r}" for r in a.ratio]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(rkeys) + "---:|" * (len(order_c) + len(a.ratio)))
    for rk in order_r:
        line = list(rk) + [fmt(val(rk, c)) for c in order_c]
        for r in a.ratio:
            x, y = r.split("/")
            vx, vy = val(rk, x), val(rk, y)
            line.append(f"{vx / vy:.2f}x" if vx is not None and vy else "")
        print("| " + " | ".join(line) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
