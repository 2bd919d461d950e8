#!/usr/bin/env python3
"""Runs a benchmark binary of two builds back to back, one benchmark at a time (so a shared
machine's load drifts through both alike), and prints a markdown table of the counters with
the ratio now / before. Used for docs/performance.md.

Usage: bench_compare.py BEFORE_BUILD NOW_BUILD BENCH FILTER... [--counters a,b] [--ratio c]
  BEFORE_BUILD, NOW_BUILD: build directories (their bench/BENCH is run);
  FILTER: one --benchmark_filter regex per row, run in this order;
  --counters: columns to show (default: iterations,cpu_s); --ratio: the counter whose
  now / before ratio is printed (default: cpu_s).
"""
import argparse
import re
import subprocess
import sys

SCALE = {'': 1.0, 'k': 1e3, 'M': 1e6, 'm': 1e-3, 'u': 1e-6, 'n': 1e-9}


def value(text):
    m = re.fullmatch(r'([-0-9.e+]+)([kMmun]?)', text)
    if not m:
        raise ValueError(f'not a benchmark counter value: {text!r}')
    return float(m.group(1)) * SCALE[m.group(2)]


def run(build, bench, pattern):
    out = subprocess.run([f'{build}/bench/{bench}', f'--benchmark_filter={pattern}'],
                         capture_output=True, text=True, check=True).stdout
    rows = [line for line in out.splitlines() if re.match(r'^[A-Za-z_]+/', line)]
    if len(rows) != 1:
        sys.exit(f'{bench} --benchmark_filter={pattern}: expected one benchmark, got {len(rows)}')
    return dict((k, value(v)) for k, v in re.findall(r'(\w+)=([-0-9.e+]+[kMmun]?)', rows[0]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('before')
    parser.add_argument('now')
    parser.add_argument('bench')
    parser.add_argument('filters', nargs='+')
    parser.add_argument('--counters', default='iterations,cpu_s')
    parser.add_argument('--ratio', default='cpu_s')
    a = parser.parse_args()
    counters = a.counters.split(',')
    print('| benchmark | ' + ' | '.join(f'{c} before → now' for c in counters) +
          f' | {a.ratio} now / before |')
    print('|---|' + '---:|' * (len(counters) + 1))
    for f in a.filters:
        before = run(a.before, a.bench, f)
        now = run(a.now, a.bench, f)
        cells = [f'{before.get(c, float("nan")):.4g} → {now.get(c, float("nan")):.4g}'
                 for c in counters]
        ratio = now[a.ratio] / before[a.ratio]
        print(f'| {f} | ' + ' | '.join(cells) + f' | {ratio:.3f} |', flush=True)


if __name__ == '__main__':
    main()
