#!/usr/bin/env python3
"""Plots of an experiment's cells (the JSON Lines `panda-planner experiment --out x.jsonl`
writes), for the book: the reach rate of each setting with its 95 % Wilson interval, and the
convergence curve ||q - q_goal|| against iteration (median and quartiles over the setting's
cells), every setting overlaid, and with `--heatmap X Y` the median final error over two
grid keys (the other keys pooled).

    python3 scripts/plot-experiment.py CELLS.jsonl OUT_PREFIX [--title TEXT] [--heatmap X Y]

writes OUT_PREFIX-reach.svg, OUT_PREFIX-convergence.svg and OUT_PREFIX-heatmap.svg. The SVG
carries no date and fixed ids, so the same cells always give the same files. Needs
matplotlib (`python3 -m pip install matplotlib`); the tests do not run it.
"""

import argparse
import json
import math
from collections import defaultdict

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams["svg.hashsalt"] = "panda-planner"

Z95 = 1.959963984540054


def wilson(reached, total):
    """The 95 % Wilson score interval of reached/total."""
    if total == 0:
        return (0.0, 1.0)
    p = reached / total
    denominator = 1 + Z95**2 / total
    centre = (p + Z95**2 / (2 * total)) / denominator
    half = Z95 * math.sqrt(p * (1 - p) / total + Z95**2 / (4 * total**2)) / denominator
    return (max(0.0, centre - half), min(1.0, centre + half))


def label(values, keys=None):
    """The setting's values, only those of `keys` (the ones that vary) when given."""
    shown = {k: v for k, v in values.items() if keys is None or k in keys}
    return ", ".join(f"{k}={v}" for k, v in shown.items()) or "defaults"


def varying_keys(settings):
    """The grid keys whose value differs between settings."""
    values = [cells[0]["values"] for cells in settings.values()]
    return {k for k in values[0] if len({str(v.get(k)) for v in values}) > 1}


# More settings than this get no quartile bands: they would hide each other.
MAX_BANDS = 6


def quantile(sorted_values, q):
    position = (len(sorted_values) - 1) * q
    low, high = math.floor(position), math.ceil(position)
    return sorted_values[low] + (sorted_values[high] - sorted_values[low]) * (position - low)


def error_at(curve, iteration):
    """The curve's error at `iteration`: linear between its points, its last value after."""
    if iteration >= curve[-1][0]:
        return curve[-1][1]
    for (i0, e0), (i1, e1) in zip(curve, curve[1:]):
        if i0 <= iteration <= i1:
            return e0 if i1 == i0 else e0 + (e1 - e0) * (iteration - i0) / (i1 - i0)
    return curve[0][1]


def settings_of(cells):
    settings = defaultdict(list)
    for cell in cells:
        settings[cell["setting"]].append(cell)
    return dict(sorted(settings.items()))


def plot_reach(settings, title, path):
    keys = varying_keys(settings)
    names, rates, lows, highs = [], [], [], []
    for cells in settings.values():
        reached = sum(cell["status"] == "reached" for cell in cells)
        low, high = wilson(reached, len(cells))
        rate = reached / len(cells)
        names.append(f"{label(cells[0]['values'], keys)}\n{reached}/{len(cells)}")
        rates.append(rate)
        lows.append(rate - low)
        highs.append(high - rate)
    figure, axes = plt.subplots(figsize=(max(4, 1.2 * len(names)), 3.2))
    axes.bar(range(len(names)), rates, yerr=[lows, highs], capsize=4, color="#4a7ab5")
    axes.set_xticks(range(len(names)), names, fontsize=7)
    axes.set_ylim(0, 1.05)
    axes.set_ylabel("reach rate (95 % Wilson)")
    axes.set_title(title, fontsize=9)
    figure.tight_layout()
    figure.savefig(path, metadata={"Date": None})
    plt.close(figure)


def plot_convergence(settings, title, path):
    keys = varying_keys(settings)
    figure, axes = plt.subplots(figsize=(9, 4))
    for cells in settings.values():
        curves = [cell["convergence"] for cell in cells if cell.get("convergence")]
        if not curves:
            continue
        last = max(curve[-1][0] for curve in curves)
        grid = [round(last * k / 100) for k in range(101)]
        at = [sorted(error_at(curve, i) for curve in curves) for i in grid]
        median = [quantile(values, 0.5) for values in at]
        line = axes.plot(grid, median, label=label(cells[0]["values"], keys), linewidth=1.2)[0]
        if len(settings) > MAX_BANDS:
            continue
        axes.fill_between(
            grid,
            [quantile(values, 0.25) for values in at],
            [quantile(values, 0.75) for values in at],
            color=line.get_color(),
            alpha=0.15,
        )
    axes.set_xlabel("iteration")
    axes.set_ylabel("‖q − q_goal‖ (rad)")
    axes.set_title(title, fontsize=9)
    axes.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    figure.tight_layout()
    figure.savefig(path, metadata={"Date": None})
    plt.close(figure)


def plot_heatmap(cells, keys, title, path):
    x_key, y_key = keys
    xs = sorted({str(cell["values"][x_key]) for cell in cells})
    ys = sorted({str(cell["values"][y_key]) for cell in cells})
    errors = defaultdict(list)
    for cell in cells:
        errors[(str(cell["values"][x_key]), str(cell["values"][y_key]))].append(
            cell["final_error"]
        )
    grid = [[quantile(sorted(errors[(x, y)]), 0.5) for x in xs] for y in ys]
    figure, axes = plt.subplots(figsize=(1.6 * len(xs) + 1.5, 1.0 * len(ys) + 1.2))
    image = axes.imshow(grid, cmap="viridis_r", aspect="auto")
    for row, y in enumerate(ys):
        for column, x in enumerate(xs):
            reached = sum(
                c["status"] == "reached"
                for c in cells
                if (str(c["values"][x_key]), str(c["values"][y_key])) == (x, y)
            )
            count = len(errors[(x, y)])
            axes.text(column, row, f"{grid[row][column]:.2f}\n{reached}/{count}", ha="center",
                      va="center", fontsize=7, color="white")
    axes.set_xticks(range(len(xs)), xs, fontsize=7)
    axes.set_yticks(range(len(ys)), ys, fontsize=7)
    axes.set_xlabel(x_key)
    axes.set_ylabel(y_key)
    figure.colorbar(image, label="median final error (rad)")
    axes.set_title(title, fontsize=9)
    figure.tight_layout()
    figure.savefig(path, metadata={"Date": None})
    plt.close(figure)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cells")
    parser.add_argument("out_prefix")
    parser.add_argument("--title", default="")
    parser.add_argument("--heatmap", nargs=2, metavar=("X", "Y"))
    args = parser.parse_args()
    with open(args.cells, encoding="utf-8") as lines:
        cells = [json.loads(line) for line in lines if line.strip()]
    if not cells:
        raise SystemExit(f"{args.cells}: no cells")
    settings = settings_of(cells)
    plot_reach(settings, args.title, f"{args.out_prefix}-reach.svg")
    plot_convergence(settings, args.title, f"{args.out_prefix}-convergence.svg")
    if args.heatmap:
        missing = [k for k in args.heatmap if k not in cells[0]["values"]]
        if missing:
            raise SystemExit(f"--heatmap: {missing[0]} is not a grid key of these cells")
        plot_heatmap(cells, args.heatmap, args.title, f"{args.out_prefix}-heatmap.svg")


if __name__ == "__main__":
    main()
