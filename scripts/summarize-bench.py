#!/usr/bin/env python3
"""Summarise tilelab timing CSVs (one per run) into a Markdown table.

Usage: scripts/summarize-bench.py [--warmup N] CSV...
Per file: median (and p95) over the frames after warm-up of gpu_frame_ms, the per-pass GPU
times, cpu tiling and upload times, and the last frame's tile statistics. Standard library only.
"""
import csv, statistics, sys

def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(len(xs) * p))] if xs else float('nan')

def main(argv):
    warm = 10
    if argv and argv[0] == '--warmup':
        warm = int(argv[1]); argv = argv[2:]
    cols = ['gpu_frame_ms', 'depth_prepass_ms', 'gpu_tiling_ms', 'shading_ms', 'cpu_tiling_ms', 'upload_ms']
    print('| scene | renderer | layout | lights | tile | depth | frame ms (median) | p95 | depth pre-pass | GPU tiling | shading | CPU tiling | upload | max/tile | dropped refs |')
    print('|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|')
    for path in argv:
        rows = list(csv.DictReader(open(path)))[warm:]
        if not rows:
            continue
        med = {}
        for c in cols:
            xs = [float(r[c]) for r in rows if r.get(c)]
            med[c] = (statistics.median(xs), pct(xs, 0.95)) if xs else None
        f = lambda c, i=0: f'{med[c][i]:.3f}' if med[c] else ''
        last = rows[-1]
        scene = last['scene'].split('/')[-1]
        print(f"| {scene} | {last['renderer']} | {last['cpu_layout'] if last['renderer'] == 'tiled-cpu' else ''} | {last['lights']} | "
              f"{last['tile_size']} | {last['tile_depth']} | {f('gpu_frame_ms')} | {f('gpu_frame_ms', 1)} | {f('depth_prepass_ms')} | "
              f"{f('gpu_tiling_ms')} | {f('shading_ms')} | {f('cpu_tiling_ms')} | {f('upload_ms')} | "
              f"{last.get('max_tile_lights', '')} | {last.get('dropped_refs', '')} |")

if __name__ == '__main__':
    main(sys.argv[1:])
