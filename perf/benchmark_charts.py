#!/usr/bin/python3
"""Charts of the solver benchmark from the CSV files of delassus_benchmark.

    perf/benchmark_charts.py --summary S.csv --history H.csv [--wear W.csv] [--out docs/figures]

Writes bench-work-precision.png (per family: median time to reach each tolerance, per option
set), bench-histories.png (error against time on one problem per family), bench-profile-1e-4.png
and bench-profile-1e-8.png (Dolan-More performance profiles over every problem), bench-failure-
map.png (converged / not converged / refused, option set x sweep value, per generated family)
and, with --wear, bench-wear-tradeoff.png (final damage and mean friction of the wear case
against the solves' time, one point per solver tolerance). Also importable: make_benchmarks.py uses
load_summary, load_history and time_to_reach for its tables.
"""
import argparse
import csv
import math
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CONVERGED = "CONVERGED_ERROR_TOL"
TOLERANCES = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
GENERATED = ["mass_ratio", "friction", "alert_distance", "duplicated", "time_step",
             "cohesive_contact", "cohesive_zone", "column"]


def finish_grid(figure, axes, title, out, name):
    """One legend for a grid of axes (each label once), the title, and the PNG written."""
    handles, labels = [], []
    for axis in axes:
        for h, lab in zip(*axis.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    figure.legend(handles, labels, loc="lower center", ncol=min(10, len(labels)), fontsize=8)
    figure.suptitle(title, fontsize=10)
    figure.tight_layout(rect=(0, 0.05, 1, 0.96))
    path = os.path.join(out, name)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def load_summary(path):
    rows = []
    with open(path, newline="") as stream:
        for row in csv.DictReader(stream):
            if row["reason"] == "unreadable":
                continue
            for key in ("value", "seconds", "error", "tolerance"):
                row[key] = number(row[key])
            for key in ("contacts", "unknowns", "dofs", "iterations", "repeat", "dimension"):
                row[key] = int(row[key])
            rows.append(row)
    return rows


def load_history(path):
    """(problem, option_set, repeat) -> [(iteration, seconds, error)] in order."""
    history = defaultdict(list)
    with open(path, newline="") as stream:
        for row in csv.DictReader(stream):
            history[(row["problem"], row["option_set"], int(row["repeat"]))].append(
                (int(row["iteration"]), number(row["seconds"]), number(row["error"])))
    return history


def time_to_reach(row, history, tolerance):
    """Seconds until the framework's error first was <= tolerance in this solve; inf if never."""
    if row["reason"] == "refused":
        return math.inf
    for _, seconds, error in history.get((row["problem"], row["option_set"], row["repeat"]), []):
        if error <= tolerance:
            return seconds
    # Strategies that measure only at the end (pivoting) reach it at the final check.
    if row["error"] <= tolerance:
        return row["seconds"]
    return math.inf


def option_sets(rows):
    seen = []
    for row in rows:
        if row["option_set"] not in seen:
            seen.append(row["option_set"])
    return seen


def colours(names):
    # tab20's dark shades first, then its light ones: distinct for up to 20 option sets.
    cmap = plt.get_cmap("tab20")
    order = list(range(0, 20, 2)) + list(range(1, 20, 2))
    return {name: cmap(order[k % 20]) for k, name in enumerate(names)}


def median(values):
    values = sorted(values)
    n = len(values)
    if n == 0:
        return math.nan
    return values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2])


def families(rows):
    seen = []
    for row in rows:
        if row["family"] not in seen:
            seen.append(row["family"])
    return seen


def grid(count, width=4):
    columns = min(width, count)
    lines = (count + columns - 1) // columns
    figure, axes = plt.subplots(lines, columns, figsize=(4.2 * columns, 3.3 * lines), squeeze=False)
    flat = [a for line in axes for a in line]
    for extra in flat[count:]:
        extra.axis("off")
    return figure, flat[:count]


def work_precision(rows, history, out):
    sets = option_sets(rows)
    colour = colours(sets)
    fams = families(rows)
    figure, axes = grid(len(fams))
    for axis, family in zip(axes, fams):
        members = [r for r in rows if r["family"] == family and r["repeat"] == 0]
        problems = sorted({r["problem"] for r in members})
        for name in sets:
            mine = [r for r in members if r["option_set"] == name]
            xs, ys = [], []
            for tolerance in TOLERANCES:
                times = [time_to_reach(r, history, tolerance) for r in mine]
                reached = [t for t in times if math.isfinite(t)]
                # A point only where at least half of the family's problems got there.
                if len(reached) * 2 >= max(1, len(problems)):
                    xs.append(max(median(reached), 1e-6))
                    ys.append(tolerance)
            if xs:
                axis.loglog(xs, ys, "o-", color=colour[name], label=name, ms=3)
        axis.set_title(f"{family} ({len(problems)} problems)", fontsize=9)
        axis.set_xlabel("median time to reach (s)", fontsize=8)
        axis.set_ylabel("common error", fontsize=8)
        axis.invert_yaxis()
        axis.grid(True, which="major", alpha=0.3)
        axis.tick_params(labelsize=7)
    return finish_grid(figure, axes, "Work-precision: median time to reach each tolerance (points only where at "
                    "least half of the family's problems reach it)", out, "bench-work-precision.png")


def representative_problems(rows):
    """One problem per family: the middle point of a sweep, the first file of a file set."""
    chosen = []
    for family in families(rows):
        problems = []
        for r in rows:
            if r["family"] == family and r["problem"] not in problems:
                problems.append(r["problem"])
        chosen.append(problems[len(problems) // 2] if family in GENERATED else problems[0])
    return chosen


def histories(rows, history, out):
    sets = option_sets(rows)
    colour = colours(sets)
    problems = representative_problems(rows)
    figure, axes = grid(len(problems))
    for axis, problem in zip(axes, problems):
        for name in sets:
            samples = history.get((problem, name, 0), [])
            samples = [(s, e) for _, s, e in samples if e > 0 and math.isfinite(e)]
            if samples:
                # One sample (pivoting measures at the end only) shows as a marker.
                axis.loglog([max(s, 1e-6) for s, _ in samples], [e for _, e in samples],
                            color=colour[name], label=name, lw=1,
                            marker="o" if len(samples) == 1 else None, ms=3)
        axis.set_title(problem, fontsize=8)
        axis.set_xlabel("seconds", fontsize=8)
        axis.set_ylabel("common error", fontsize=8)
        axis.axhline(1e-8, color="grey", lw=0.5, ls=":")
        axis.tick_params(labelsize=7)
    return finish_grid(figure, axes, "Convergence histories: the framework's error against time, one problem per "
                    "family", out, "bench-histories.png")


def profile_data(rows, history, tolerance):
    """option set -> sorted performance ratios over every problem (inf where not solved)."""
    times = defaultdict(dict)
    for r in rows:
        if r["repeat"] != 0:
            continue
        times[r["problem"]][r["option_set"]] = time_to_reach(r, history, tolerance)
    sets = option_sets(rows)
    ratios = {name: [] for name in sets}
    for problem, per_set in times.items():
        finite = [t for t in per_set.values() if math.isfinite(t)]
        if not finite:
            continue  # nobody solved it: it says nothing about the ranking
        best = max(min(finite), 1e-6)
        for name in sets:
            t = per_set.get(name, math.inf)
            ratios[name].append(max(t, 1e-6) / best if math.isfinite(t) else math.inf)
    return {name: sorted(v) for name, v in ratios.items()}


def performance_profile(rows, history, tolerance, out):
    data = profile_data(rows, history, tolerance)
    colour = colours(list(data))
    figure, axis = plt.subplots(figsize=(7, 4.5))
    top = 1.0
    for name, ratios in data.items():
        finite = [r for r in ratios if math.isfinite(r)]
        if finite:
            top = max(top, max(finite))
    top *= 2
    for name, ratios in data.items():
        n = len(ratios)
        if n == 0:
            continue
        xs, ys = [1.0], [0.0]
        for k, r in enumerate(ratios):
            if not math.isfinite(r):
                break
            xs += [r, r]
            ys += [ys[-1], (k + 1) / n]
        xs.append(top)
        ys.append(ys[-1])
        axis.plot(xs, ys, color=colour[name], label=name, lw=1.4)
    axis.set_xscale("log", base=2)
    axis.set_ylim(0, 1.02)
    axis.set_xlim(1, top)
    axis.set_xlabel("time / best time on the problem (τ)")
    axis.set_ylabel("fraction of problems solved within τ × best")
    count = len(next(iter(data.values()), []))
    axis.set_title(f"Performance profile (Dolan-Moré), tolerance {tolerance:g}, {count} problems")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize=8, loc="lower right")
    figure.tight_layout()
    path = os.path.join(out, f"bench-profile-{tolerance:.0e}.png".replace("e-0", "e-"))
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def failure_map(rows, out):
    sets = option_sets(rows)
    fams = [f for f in GENERATED if any(r["family"] == f for r in rows)]
    figure, axes = grid(len(fams))
    palette = {"converged": (0.30, 0.69, 0.29), "failed": (0.89, 0.10, 0.11),
               "refused": (0.75, 0.75, 0.75)}
    for axis, family in zip(axes, fams):
        members = [r for r in rows if r["family"] == family and r["repeat"] == 0]
        values = sorted({r["value"] for r in members})
        image = [[(1, 1, 1)] * len(values) for _ in sets]
        for r in members:
            i, j = sets.index(r["option_set"]), values.index(r["value"])
            state = ("converged" if r["reason"] == CONVERGED else
                     "refused" if r["reason"] == "refused" else "failed")
            image[i][j] = palette[state]
            if state != "refused":
                label = f"{r['seconds']:.2g}" if state == "converged" else f"{r['error']:.0e}"
                axis.text(j, i, label, ha="center", va="center", fontsize=5.5)
        axis.imshow(image, aspect="auto")
        axis.set_xticks(range(len(values)))
        axis.set_xticklabels([f"{v:g}" for v in values], fontsize=7, rotation=30)
        axis.set_yticks(range(len(sets)))
        axis.set_yticklabels(sets, fontsize=7)
        parameter = next((r["parameter"] for r in members), "")
        axis.set_title(f"{family}: {parameter}", fontsize=9)
    figure.suptitle("Failure map: green converged (cell: seconds), red not converged in the "
                    "budget (cell: final error), grey refused", fontsize=10)
    figure.tight_layout(rect=(0, 0, 1, 0.96))
    path = os.path.join(out, "bench-failure-map.png")
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def wear_tradeoff(path_csv, out):
    with open(path_csv, newline="") as stream:
        rows = [{k: number(v) for k, v in row.items()} for row in csv.DictReader(stream)]
    # Against the solves' time: the run's wall time also holds a settling phase that does not
    # depend on the tolerance (make_benchmarks.py tabulates both).
    rows.sort(key=lambda r: r["solve_seconds"])
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
    for axis, key, label in ((left, "final_damage", "final damage 1 − β"),
                             (right, "mean_friction", "mean friction μ (second half)")):
        axis.semilogx([r["solve_seconds"] for r in rows], [r[key] for r in rows], "o-")
        for r in rows:
            axis.annotate(f"tol {r['tolerance']:.0e}", (r["solve_seconds"], r[key]), fontsize=7,
                          textcoords="offset points", xytext=(4, 4))
        axis.set_xlabel("solve time of the 100 steps (s)")
        axis.set_ylabel(label)
        axis.grid(True, alpha=0.3)
    figure.suptitle("Wear case, 100 steps: what the solver tolerance changes in the answer, and "
                    "what it costs", fontsize=10)
    figure.tight_layout()
    path = os.path.join(out, "bench-wear-tradeoff.png")
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--summary", required=True)
    parser.add_argument("--history", required=True)
    parser.add_argument("--wear")
    parser.add_argument("--out", default="docs/figures")
    args = parser.parse_args()
    rows = load_summary(args.summary)
    history = load_history(args.history)
    os.makedirs(args.out, exist_ok=True)
    paths = [work_precision(rows, history, args.out), histories(rows, history, args.out),
             performance_profile(rows, history, 1e-4, args.out),
             performance_profile(rows, history, 1e-8, args.out), failure_map(rows, args.out)]
    if args.wear:
        paths.append(wear_tradeoff(args.wear, args.out))
    for path in paths:
        print("wrote", path)


if __name__ == "__main__":
    main()
