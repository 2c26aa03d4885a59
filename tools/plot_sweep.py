#!/usr/bin/env python3
"""Plots a planner scaling sweep (cosmik-bench --sweep, its sweep.json): per scenario, p50 step
time against K (log-log), one line per T and thread count, and below it the p50 speed-up of each
thread count over one thread against K."""
import json
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, NullLocator  # noqa: E402

LINESTYLES = ["-", "--", ":", "-."]


def main():
    if len(sys.argv) != 3:
        print("usage: plot_sweep.py SWEEP.json OUT.png", file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        sweep = json.load(f)
    configs = sweep["configurations"]
    if not configs:
        print(f"plot_sweep: no configurations in {sys.argv[1]}", file=sys.stderr)
        return 1
    scenarios = list(dict.fromkeys(c["scenario"] for c in configs))
    horizons = sorted({c["horizon"] for c in configs})
    threads = sorted({c["threads"] for c in configs})
    colour = {t: f"C{i}" for i, t in enumerate(horizons)}
    style = {n: LINESTYLES[i % len(LINESTYLES)] for i, n in enumerate(threads)}
    pairs = {c["scenario"]: c["pairs"] for c in configs}
    samples = sorted({c["samples"] for c in configs})
    speedups = sweep.get("speedups", [])
    plain = FuncFormatter(lambda v, _: f"{v:g}")  # 4, not 4x10^0

    rows = 2 if speedups else 1
    fig, axes = plt.subplots(rows, len(scenarios), figsize=(4.2 * len(scenarios), 7.5 if rows == 2 else 5),
                             squeeze=False, sharex=True, gridspec_kw={"height_ratios": [2, 1][:rows]})
    for col, scenario in enumerate(scenarios):
        ax_t = axes[0][col]
        ax_s = axes[1][col] if rows == 2 else None
        lines = defaultdict(list)
        for c in configs:
            if c["scenario"] == scenario:
                lines[(c["horizon"], c["threads"])].append((c["samples"], c["plan_ms_p50"]))
        for (t, n), pts in sorted(lines.items()):
            pts.sort()
            ax_t.plot([k for k, _ in pts], [ms for _, ms in pts], marker="o", color=colour[t],
                      linestyle=style[n], label=f"T={t}, {n} thr")
        ax_t.set_xscale("log")
        ax_t.set_yscale("log")
        ax_t.set_xticks(samples)
        ax_t.xaxis.set_major_formatter(plain)
        ax_t.xaxis.set_minor_locator(NullLocator())
        ax_t.yaxis.set_major_formatter(plain)
        ax_t.yaxis.set_minor_formatter(plain)
        ax_t.set_title(f"{scenario} ({pairs[scenario]} pairs)")
        ax_t.grid(True, which="both", alpha=0.3)
        if col == 0:
            ax_t.set_ylabel("p50 step time [ms]")
            ax_t.legend(fontsize=7)
        (ax_s or ax_t).set_xlabel("K (rollouts)")
        if ax_s is None:
            continue
        speed = defaultdict(list)
        for s in speedups:
            if s["scenario"] == scenario:
                speed[(s["horizon"], s["threads"])].append((s["samples"], s["speedup_p50"]))
        for (t, n), pts in sorted(speed.items()):
            pts.sort()
            ax_s.plot([k for k, _ in pts], [x for _, x in pts], marker="o", color=colour[t],
                      linestyle=style[n], label=f"T={t}, {n} over 1")
        for n in threads[1:]:
            ax_s.axhline(n, color="grey", linewidth=0.8, linestyle=style[n])  # ideal
        ax_s.axhline(1.0, color="red", linewidth=0.8)
        ax_s.set_ylim(bottom=0.0)
        ax_s.grid(True, which="both", alpha=0.3)
        if col == 0:
            ax_s.set_ylabel("p50 speed-up over 1 thread")
            ax_s.legend(fontsize=7)
    m = sweep.get("machine", {})
    fig.suptitle(f"cosmik-bench --sweep ({sweep.get('method', '?')}): {sweep.get('steps', '?')} steps per "
                 f"configuration, {m.get('cores', '?')} cores, 1-min load "
                 f"{m.get('loadavg_1min_start', float('nan')):.2f} -> {m.get('loadavg_1min_end', float('nan')):.2f}",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
