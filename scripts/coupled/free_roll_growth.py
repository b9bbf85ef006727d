#!/usr/bin/env python3
"""Peaks of a free-to-roll history and the growth of the amplitude per cycle.

    scripts/coupled/free_roll_growth.py HISTORY.csv [HISTORY.csv ...] [--csv OUT.csv]

HISTORY.csv is `wingrock solve`'s unsteady history (columns step, t, phi [rad], ...; '#' lines skipped).
Each extremum of phi (a sample larger / smaller than both neighbours) is refined by the parabola through
it and its neighbours. Half-cycle growth g = ln(|peak_k+1| / |peak_k|) between successive opposite peaks;
the growth per cycle is 2 g (positive: the oscillation grows), reported against the mean amplitude of
the pair, and the period is twice the time between them. The first extremum is the release (phi0 at
rest), which the table lists but does not pair (its half cycle includes the start of BDF2 from BDF1).
"""
import argparse
import csv
import math
import sys


def read_history(path):
    t, phi = [], []
    with open(path) as f:
        header = None
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            row = line.strip().split(',')
            if header is None:
                header = row
                it, ip = header.index('t'), header.index('phi')
                continue
            t.append(float(row[it]))
            phi.append(math.degrees(float(row[ip])))
    return t, phi


def extrema(t, phi):
    out = []
    for k in range(1, len(phi) - 1):
        a, b, c = phi[k - 1], phi[k], phi[k + 1]
        if (b > a and b >= c) or (b < a and b <= c):
            denom = a - 2.0 * b + c
            s = 0.5 * (a - c) / denom if denom != 0.0 else 0.0  # vertex offset in steps
            dt = t[k + 1] - t[k]
            out.append((t[k] + s * dt, b - 0.25 * (a - c) * s))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('histories', nargs='+')
    ap.add_argument('--csv', help='write the pairs (file, t, amplitude_deg, growth_per_cycle, period_s)')
    a = ap.parse_args()
    rows = []
    for path in a.histories:
        t, phi = read_history(path)
        if len(t) < 3:
            print(f'{path}: fewer than 3 samples', file=sys.stderr)
            continue
        peaks = [(t[0], phi[0])] + extrema(t, phi)
        print(f'{path}: {len(t)} samples to t = {t[-1]:.4f} s; extrema (t s, phi deg): ' +
              ', '.join(f'({p[0]:.4f}, {p[1]:+.3f})' for p in peaks))
        for (t0, p0), (t1, p1) in zip(peaks[1:], peaks[2:]):
            if p0 * p1 >= 0.0:
                continue
            g = 2.0 * math.log(abs(p1) / abs(p0))
            rows.append((path, 0.5 * (t0 + t1), 0.5 * (abs(p0) + abs(p1)), g, 2.0 * (t1 - t0)))
            print(f'  t {0.5 * (t0 + t1):.4f} s  amplitude {0.5 * (abs(p0) + abs(p1)):7.3f} deg  '
                  f'growth {100.0 * g:+7.3f} % per cycle  period {2.0 * (t1 - t0):.4f} s')
    if a.csv:
        with open(a.csv, 'w', newline='') as f:
            w = csv.writer(f)
            w.writerow(['file', 't_s', 'amplitude_deg', 'growth_per_cycle', 'period_s'])
            w.writerows(rows)


if __name__ == '__main__':
    main()
