#!/usr/bin/env python3
"""Fits the smoother's cost per Levenberg-Marquardt iteration (bench_smoother's
s_per_iteration counter, corner stage) as a straight line in the trajectory length and in the
number of corners, and prints the table and both fits with R². For docs/performance.md.

Usage: build/release/bench/bench_smoother --benchmark_filter='(Length|Cameras)/.*/poses:0/' \\
         | apps/scripts/bench_fit.py
"""
import re
import sys

SCALE = {'': 1.0, 'k': 1e3, 'M': 1e6, 'm': 1e-3, 'u': 1e-6}


def value(text):
    m = re.fullmatch(r'([-0-9.e+]+)([kMmu]?)', text)
    return float(m.group(1)) * SCALE[m.group(2)]


def fit(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    ss_res = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    return a, b, 1.0 - ss_res / ss_tot


rows = []
for line in sys.stdin:
    if not re.match(r'^(Length|Cameras)/', line):
        continue
    counters = {k: value(v) for k, v in re.findall(r'(\w+)=([-0-9.e+]+[kMmu]?)', line)}
    if 's_per_iteration' not in counters:
        sys.exit('no s_per_iteration counter: a bench_smoother of this checkout is needed')
    rows.append(('/'.join(line.split('/')[:3]), counters))
if len(rows) < 2:
    sys.exit('expected the Length and Cameras corner-mode rows of bench_smoother on stdin')

print('| benchmark | length m | poses | corners | main iterations | s / iteration | '
      'evaluation | linear solver | µs per corner |')
print('|---|---:|---:|---:|---:|---:|---:|---:|---:|')
for name, c in rows:
    print(f"| {name} | {c['length_m']:.0f} | {c['poses']:.0f} | {c['corners']:.0f} | "
          f"{c['main_iterations']:.0f} | {c['s_per_iteration']:.4f} | "
          f"{c['eval_s_per_iteration']:.4f} | {c['linear_s_per_iteration']:.4f} | "
          f"{1e6 * c['s_per_iteration'] / c['corners']:.2f} |")
length_rows = [c for name, c in rows if name.startswith('Length')]
if len(length_rows) >= 2:
    a, b, r2 = fit([c['length_m'] for c in length_rows], [c['s_per_iteration'] for c in length_rows])
    print(f'\nper iteration vs length (7 cameras): {a:.4f} s + {1e3 * b:.4f} ms/m, R² = {r2:.4f}')
a, b, r2 = fit([c['corners'] for _, c in rows], [c['s_per_iteration'] for _, c in rows])
print(f'per iteration vs corners (every row): {a:.4f} s + {1e6 * b:.3f} µs/corner, R² = {r2:.4f}')
