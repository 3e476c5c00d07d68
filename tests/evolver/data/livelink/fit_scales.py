#!/usr/bin/env python3
"""Fit Live Link Face's eye angles to its EyeLook curves, and tally the timecode's frame
steps, on takes the app recorded. Usage: python3 fit_scales.py TAKE.csv...

For each eye, least squares without intercept over every row of every take:
  Yaw   = a_out * EyeLookOut + a_in * EyeLookIn
  Pitch = a_up  * EyeLookUp  + a_down * EyeLookDown
(rad per unit of curve). Prints each take's fit and the pooled fit, and the steps of the
timecode's FF field between consecutive rows (mod 60)."""
import collections, csv, math, sys


def rows_of(path):
    r = [x for x in csv.reader(open(path, newline="")) if x]
    head = r[0]
    return head, [x for x in r[1:] if len(x) == len(head)]


def lstsq2(x1, x2, y):
    """y ~ c1*x1 + c2*x2 (no intercept): the 2x2 normal equations; R^2 and rms residual."""
    s11 = sum(a * a for a in x1); s22 = sum(b * b for b in x2); s12 = sum(a * b for a, b in zip(x1, x2))
    t1 = sum(a * v for a, v in zip(x1, y)); t2 = sum(b * v for b, v in zip(x2, y))
    det = s11 * s22 - s12 * s12
    c1 = (t1 * s22 - t2 * s12) / det; c2 = (t2 * s11 - t1 * s12) / det
    res = [v - c1 * a - c2 * b for a, b, v in zip(x1, x2, y)]
    mean = sum(y) / len(y)
    ss = sum((v - mean) ** 2 for v in y)
    return c1, c2, 1 - sum(r * r for r in res) / ss, math.sqrt(sum(r * r for r in res) / len(res))


def fit(head, rows, side):
    col = lambda name: [float(x[head.index(name)]) for x in rows]
    out = {}
    for angle, a, b in (("Yaw", "Out", "In"), ("Pitch", "Up", "Down")):
        out[angle] = lstsq2(col(f"EyeLook{a}{side}"), col(f"EyeLook{b}{side}"), col(f"{side}Eye{angle}"))
    return out


def show(name, n, f):
    for side, g in f.items():
        (yo, yi, ry, ey), (pu, pd, rp, ep) = g["Yaw"], g["Pitch"]
        print(f"{name:16s} {n:6d} {side:5s} yaw/out {yo:+.3f} yaw/in {yi:+.3f} (R2 {ry:.3f}, rms {ey:.3f})"
              f"  pitch/up {pu:+.3f} pitch/down {pd:+.3f} (R2 {rp:.3f}, rms {ep:.3f})")


everything = None
for path in sys.argv[1:]:
    head, rows = rows_of(path)
    ff = [int(x[0].split(":")[3].split(".")[0]) for x in rows]
    steps = collections.Counter((b - a) % 60 for a, b in zip(ff, ff[1:]))
    print(f"{path}: {len(rows)} rows, {rows[0][0]} .. {rows[-1][0]}, FF max {max(ff)}, FF steps {dict(steps.most_common(4))}")
    show(path.split("/")[-1], len(rows), {s: fit(head, rows, s) for s in ("Left", "Right")})
    everything = (head, rows) if everything is None else (head, everything[1] + rows)
head, rows = everything
show("pooled", len(rows), {s: fit(head, rows, s) for s in ("Left", "Right")})
