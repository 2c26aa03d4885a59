#!/usr/bin/env python3
"""Draws the figures of `cosmik-bench --report DIR` from its figures.json: per scenario, the
distance to the obstacles over time (min_clearance_m of each trial's trajectory CSV, one colour
per method), and the CDF of planning time per method over every step of every scenario."""
import csv
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"cosmik": "tab:blue", "vanilla": "tab:orange", "gbmpc": "tab:green"}


def clearance_series(path):
    """Time [s] and the smallest robot-obstacle clearance [cm] at each logged plant step."""
    t, d = [], []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            value = float(row["min_clearance_m"])
            if math.isfinite(value):
                t.append(float(row["t_s"]))
                d.append(100.0 * value)
    return t, d


def main():
    if len(sys.argv) != 3:
        print("usage: plot_report.py FIGURES.json OUT_DIR", file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        runs = json.load(f)
    out = sys.argv[2]
    if not runs:
        print(f"plot_report: no runs in {sys.argv[1]}", file=sys.stderr)
        return 1
    by_scenario = defaultdict(list)
    for run in runs:
        by_scenario[run["scenario"]].append(run)
    written = []
    for scenario, scenario_runs in by_scenario.items():
        fig, ax = plt.subplots(figsize=(7, 3.6))
        drawn = False
        for run in scenario_runs:
            colour = COLOURS.get(run["method"], None)
            for i, path in enumerate(run["trajectories"]):
                t, d = clearance_series(path)
                if not t:
                    continue
                ax.plot(t, d, color=colour, alpha=0.35 if i else 0.9, linewidth=0.8,
                        label=run["method_title"] if i == 0 else None)
                drawn = True
        if not drawn:
            plt.close(fig)
            continue  # no obstacle in this scenario: nothing to draw
        ax.axhline(0.0, color="black", linewidth=0.8)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("distance to obstacles [cm]")
        ax.set_title(f"{scenario}: smallest robot-obstacle clearance, every trial")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        path = os.path.join(out, f"distance_{scenario}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    fig, ax = plt.subplots(figsize=(6, 3.6))
    by_method = defaultdict(list)
    titles = {}
    for run in runs:
        by_method[run["method"]].extend(run["plan_ms"])
        titles[run["method"]] = run["method_title"]
    for method, samples in by_method.items():
        if not samples:
            continue
        s = sorted(samples)
        ax.step(s, [(i + 1) / len(s) for i in range(len(s))], where="post", color=COLOURS.get(method),
                label=f"{titles[method]} (p50 {s[len(s) // 2]:.1f} ms, {len(s)} steps)")
    ax.set_xscale("log")
    ax.set_xlabel("planning time per step [ms]")
    ax.set_ylabel("fraction of steps")
    ax.set_title("CDF of planning time, all scenarios")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    path = os.path.join(out, "planning_time_cdf.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)
    print("plot_report: " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
