"""MediaPipe's landmark filter, to measure what its lag does: a one-euro filter (min cut-off
0.05 Hz, beta 80, derivative cut-off 1 Hz, velocities in object sizes per second), as its
pose_landmark graph sets it, over a take's joints2d.csv.
"""
from __future__ import annotations

import csv
import math
import pathlib


class OneEuro:
    """MediaPipe's OneEuroFilter (mediapipe/util/filtering/one_euro_filter.cc), one value."""

    def __init__(self, min_cutoff=0.05, beta=80.0, d_cutoff=1.0):
        self.min_cutoff, self.beta, self.d_cutoff = min_cutoff, beta, d_cutoff
        self.x = self.raw = self.dx = None

    @staticmethod
    def alpha(cutoff, dt):
        tau = 1.0 / (2 * math.pi * cutoff)
        return 1.0 / (1.0 + tau / dt)

    def __call__(self, x, dt, value_scale):
        if self.x is None:
            self.x, self.raw, self.dx = x, x, 0.0
            return x
        d = (x - self.raw) / dt * value_scale  # from the last raw value, as MediaPipe's
        self.raw = x
        self.dx += self.alpha(self.d_cutoff, dt) * (d - self.dx)
        cutoff = self.min_cutoff + self.beta * abs(self.dx)
        self.x += self.alpha(cutoff, dt) * (x - self.x)
        return self.x


def one_euro_rows(rows: list[dict]) -> list[dict]:
    """joints2d.csv rows (csv.DictReader's) with every joint's x and y through OneEuro."""
    rows = [dict(r) for r in rows]
    joints = [k[:-2] for k in rows[0] if k.endswith("_x")]
    filters = {(j, a): OneEuro() for j in joints for a in "xy"}
    last_t = None
    for r in rows:
        t = float(r["t"])
        dt = 1 / 30 if last_t is None or t <= last_t else t - last_t
        last_t = t
        xs = [float(r[j + "_x"]) for j in joints]
        ys = [float(r[j + "_y"]) for j in joints]
        scale = ((max(xs) - min(xs)) + (max(ys) - min(ys))) / 2 or 1.0  # the object's size, px
        for j in joints:
            if float(r[j + "_x"]) == 0 and float(r[j + "_y"]) == 0:
                continue  # missing stays missing
            for a in "xy":
                r[f"{j}_{a}"] = f"{filters[(j, a)](float(r[f'{j}_{a}']), dt, 1 / scale):.2f}"
    return rows


def one_euro_take(take: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    """A copy of the take's joints2d.csv, through one_euro_rows, in the new folder `out`."""
    rows = one_euro_rows(list(csv.DictReader(open(take / "joints2d.csv"))))
    out.mkdir()
    with open(out / "joints2d.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return out
