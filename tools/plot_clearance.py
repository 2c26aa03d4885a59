#!/usr/bin/env python3
"""Plots robot-obstacle clearance, TCP speed and the torque loop's speed scale (speed and
separation monitoring) over time, the paper's distance figure: either one timeline CSV
(cosmik-pick-place --timeline: t_s, clearance_m, tcp_speed_m_s, speed_scale, ...) or every
trajectory CSV in a folder (cosmik-bench --trajectory), one line per run."""
import csv
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load_timeline(path):
    t, clear, speed, scale = [], [], [], []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            c = float(row["clearance_m"])
            t.append(float(row["t_s"]))
            clear.append(100.0 * c if math.isfinite(c) else float("nan"))  # inf: no human seen yet
            speed.append(float(row["tcp_speed_m_s"]))
            scale.append(float(row["speed_scale"]))
    return t, clear, speed, scale


def load(path):
    with open(path, newline="") as f:
        if "clearance_m" in (csv.DictReader(f).fieldnames or []):
            return load_timeline(path)
    t, clear, speed, scale = [], [], [], []
    prev = None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            ts = float(row["t_s"])
            p = (float(row["tcp_x"]), float(row["tcp_y"]), float(row["tcp_z"]))
            c = float(row["min_clearance_m"])
            if prev is not None and ts > prev[0]:
                t.append(ts)
                clear.append(100.0 * c if math.isfinite(c) else float("nan"))
                speed.append(math.dist(p, prev[1]) / (ts - prev[0]))
                scale.append(float(row["speed_scale"]))
            prev = (ts, p)
    return t, clear, speed, scale


def main():
    if len(sys.argv) != 3:
        print("usage: plot_clearance.py TIMELINE.csv|TRAJECTORY_DIR OUT.png", file=sys.stderr)
        return 2
    source = pathlib.Path(sys.argv[1])
    runs = [source] if source.is_file() else sorted(source.glob("*.csv"))
    if not runs:
        print(f"plot_clearance: no CSV files in {sys.argv[1]}", file=sys.stderr)
        return 1
    fig, (ax_c, ax_v, ax_s) = plt.subplots(3, 1, sharex=True, figsize=(9, 8))
    for path in runs:
        t, clear, speed, scale = load(path)
        # A timeline is one daemon run against the person's true capsules.
        label = "cosmikd, true clearance to the person" if path.stem == "timeline" else path.stem
        ax_c.plot(t, clear, label=label)
        ax_v.plot(t, speed, label=label)
        ax_s.plot(t, scale, label=label)
    ax_c.axhline(0.0, color="red", linewidth=1, linestyle="--", label="contact")
    ax_c.set_ylabel("min clearance [cm]")
    ax_c.legend(fontsize=8)
    ax_c.grid(True, alpha=0.3)
    ax_v.axhline(0.25, color="orange", linewidth=1, linestyle="--", label="0.25 m/s (reduced speed)")
    ax_v.set_ylabel("TCP speed [m/s]")
    ax_v.legend(fontsize=8)
    ax_v.grid(True, alpha=0.3)
    ax_s.set_ylabel("speed scale (SSM)")
    ax_s.set_ylim(-0.05, 1.05)
    ax_s.set_xlabel("time [s]")
    ax_s.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
