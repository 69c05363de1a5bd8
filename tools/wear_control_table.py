#!/usr/bin/python3
"""Compares ensembles of the three-geometry wear study run with other options (controls).

Each DIR holds the runs of `tools/wear_geometry_study.py --out DIR --seeds S -- OPTIONS`
(geometry-G-seed-S.h5). Prints, per ensemble, the means over its runs of the final damage and
the damage per pair of phases, the run-by-run difference matrix-matrix - matrix-inclusion, and
the final damage against the first ensemble's on the same seed and geometry (a seed gives every
run the same deposited discs). With --times, also the damage against the first ensemble's at
each of those times; with --figure, damage against time per ensemble, the three geometries'
means over the seeds (the paper's Figs. 12a-c, one panel per matrix-inclusion stiffness), and a
last panel of each ensemble's mean over all its runs. With --friction-window W, the mean friction
mu (eq. 9) over windows of W us, per ensemble and geometry, and against the first ensemble's run
by run in each window (the paper's Fig. 13: "when interaction between inclusion particles and
matrix particles is high, the global friction remains high for longer, except for microstructure
2"); --friction-figure draws those window means. With --at-surface, only the runs (seed and
geometry) that take the sliding at the friction surface in every ensemble are compared (the
study's check 0: a run the lower body carries whole tears under the upper body instead).

    tools/wear_control_table.py --seeds 1,2,3,4 "the paper's laws=wear-study" \\
        "no stiffness contrast=controls/contrast" ...
    tools/wear_control_table.py --seeds 1,2,4 --times 10,20,40 --figure F.png \\
        "C 1e3=c1e3" "C 1e5=c1e5" "C 1e7=c1e7"
    tools/wear_control_table.py --seeds 1,2,4 --at-surface --friction-window 10 \\
        --friction-figure F.png "C 1e3=c1e3" "C 1e5=c1e5" "C 1e7=c1e7"
"""

import argparse
import os

import numpy as np

from wear_geometry_study import (GEOMETRY_NAMES, mean_and_spread, output_of,
                                 paired_statistics, signed_mean_and_error,
                                 where_sliding_is_taken)
from wear_run_file import damage_at, scene_series

QUANTITIES = ("damage", "damage_matrix", "damage_interface", "damage_inclusion", "third_body")
ENSEMBLE_COLOURS = ("C3", "C4", "C5", "C6", "C7", "C8")  # one per ensemble, in both figures


def series_of(folder, seeds):
    """{(seed, geometry): {quantity: time series}} (with "time") of the runs in `folder`."""
    runs = {}
    for seed in seeds:
        for geometry in (1, 2, 3):
            path = output_of(folder, geometry, seed)
            if not os.path.exists(path):
                continue
            runs[(seed, geometry)] = scene_series(path, QUANTITIES + ("time", "friction"))
    return runs


def at_the_surface(folder, runs):
    """The keys (seed, geometry) of `runs` whose sliding is taken at the friction surface."""
    return {key for key in runs
            if where_sliding_is_taken(output_of(folder, key[1], key[0]))[1] ==
            "at the friction surface"}


def finals(series):
    """{(seed, geometry): {quantity: final value}} of `series_of`'s runs."""
    return {key: {q: float(s[q][-1]) for q in QUANTITIES} for key, s in series.items()}


def damages_at(series, when):
    """{(seed, geometry): damage at time `when` (us)} of the runs that reach it."""
    return {key: damage_at(s, when) for key, s in series.items() if s["time"][-1] >= when - 1e-9}


def print_against_reference(ensembles, damages, heading):
    """Per ensemble after the first, its damage minus the first's on the same seed and geometry.
    `damages` maps each ensemble's label to {(seed, geometry): damage}."""
    reference_label = ensembles[0][0]
    reference = damages[reference_label]
    shared_by_label = {label: sorted(set(damages[label]) & set(reference))
                       for label, _ in ensembles[1:]}
    if all(len(shared) < 2 for shared in shared_by_label.values()):
        return
    print(f"\ndamage against '{reference_label}'{heading}, run by run (same seed and geometry): "
          "mean ± standard error (positive in how many runs)")
    for label, shared in shared_by_label.items():
        if len(shared) < 2:
            continue
        change = [damages[label][k] - reference[k] for k in shared]
        difference, error, positive, verdict = paired_statistics(change)
        print(f"  {label:34s} {difference:+.3f} ± {error:.3f} ({positive} of {len(shared)} "
              f"positive; {verdict})")


def mean_damage(runs):
    """Time and mean damage of `runs` ({key: series}) on the shortest run's times."""
    shortest = min((s["time"] for s in runs.values()), key=lambda t: t[-1])
    return shortest, np.mean([damage_at(s, shortest) for s in runs.values()], axis=0)


def draw_figure(ensembles, path):
    """One panel per ensemble: each geometry's mean damage over the seeds against time (faint:
    the single runs); a last panel: each ensemble's mean over all its runs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = len(ensembles) + 1
    figure, axes = plt.subplots(1, panels, figsize=(3.6 * panels, 3.4), sharex=True, sharey=True)
    for axis, (label, runs) in zip(axes, ensembles):
        for (geometry, name), colour in zip(GEOMETRY_NAMES.items(), ("C0", "C1", "C2")):
            mine = {k: s for k, s in runs.items() if k[1] == geometry}
            if not mine:
                continue
            for s in mine.values():
                axis.plot(s["time"], s["damage"], color=colour, alpha=0.25, linewidth=0.7)
            runs_named = f"{len(mine)} run" + "s" * (len(mine) > 1)
            axis.plot(*mean_damage(mine), color=colour, label=f"{name} ({runs_named})")
        axis.set_title(label, fontsize=9)
        axis.legend(fontsize=7)
    for (label, runs), colour in zip(ensembles, ENSEMBLE_COLOURS):
        axes[-1].plot(*mean_damage(runs), color=colour, label=f"{label} ({len(runs)} runs)")
    axes[-1].set_title("mean over the runs", fontsize=9)
    axes[-1].legend(fontsize=7)
    for axis in axes:
        axis.grid(alpha=0.3)
        axis.set_xlabel("time (µs)")
    axes[0].set_ylabel("damage 1 - β")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    print(f"\nwrote {path}")


def friction_windows(ensembles, width):
    """The windows (a, b] of `width` us from 0 to the shortest run's end, and per ensemble label
    {(seed, geometry): mean friction over each window} (a step's value stands for the step that
    ends at its time; NaN steps, where mu is undefined, left out)."""
    end = min(s["time"][-1] for _, runs in ensembles for s in runs.values())
    edges = np.arange(0.0, end + 1e-9, width)
    windows = list(zip(edges[:-1], edges[1:]))
    means = {}
    for label, runs in ensembles:
        means[label] = {}
        for key, s in runs.items():
            t, mu = s["time"], s["friction"]
            means[label][key] = np.array([np.nanmean(mu[(t > a + 1e-9) & (t < b + 1e-9)])
                                          for a, b in windows])
    return windows, means


def print_friction_windows(ensembles, width):
    """Mean friction per window, per ensemble and geometry; then against the first ensemble, run
    by run per window, over all runs and per geometry."""
    windows, means = friction_windows(ensembles, width)
    if not windows:
        raise SystemExit(f"wear_control_table.py --friction-window {width:g}: longer than the "
                         "shortest run")
    names = " | ".join(f"{a:g}–{b:g}" for a, b in windows)
    rule = "|---" * (len(windows) + 2) + "|"
    groups = [(name, lambda k, g=g: k[1] == g) for g, name in GEOMETRY_NAMES.items()]
    groups.append(("all", lambda k: True))
    print(f"\nmean friction μ (eq. 9) over windows of {width:g} us, mean over the runs")
    print(f"| ensemble | runs | {names} |")
    print(rule)
    for label, _ in ensembles:
        for name, member in groups:
            keys = [k for k in means[label] if member(k)]
            if keys:
                row = np.mean([means[label][k] for k in keys], axis=0)
                print(f"| {label} | {name} ({len(keys)}) | " +
                      " | ".join(f"{x:.3f}" for x in row) + " |")
    reference_label = ensembles[0][0]
    reference = means[reference_label]
    print(f"\nmean friction against '{reference_label}' per window, run by run (same seed and "
          "geometry): mean ± standard error (positive in how many runs)")
    print(f"| ensemble | runs | {names} |")
    print(rule)
    for label, _ in ensembles[1:]:
        for name, member in groups:
            keys = sorted(k for k in set(means[label]) & set(reference) if member(k))
            if len(keys) < 2:
                continue
            change = np.array([means[label][k] - reference[k] for k in keys])
            cells = []
            for column in change.T:
                difference, error, positive, _ = paired_statistics(column)
                cells.append(f"{difference:+.3f} ± {error:.3f} ({positive})")
            print(f"| {label} | {name} ({len(keys)}) | " + " | ".join(cells) + " |")
    return windows, means


def draw_friction_figure(ensembles, windows, means, path):
    """One panel per geometry and one for all runs: each ensemble's mean friction per window."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    centres = [0.5 * (a + b) for a, b in windows]
    panels = list(GEOMETRY_NAMES.items()) + [(None, "all runs")]
    figure, axes = plt.subplots(1, len(panels), figsize=(3.4 * len(panels), 3.2), sharey=True)
    for axis, (geometry, title) in zip(axes, panels):
        for (label, _), colour in zip(ensembles, ENSEMBLE_COLOURS):
            keys = [k for k in means[label] if geometry is None or k[1] == geometry]
            if keys:
                axis.plot(centres, np.mean([means[label][k] for k in keys], axis=0), "o-",
                          color=colour, markersize=3, label=f"{label} ({len(keys)})")
        axis.set_title(title, fontsize=9)
        axis.set_xlabel("time (µs)")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7)
    axes[0].set_ylabel(f"mean μ over {windows[0][1] - windows[0][0]:g} µs")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    print(f"\nwrote {path}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", required=True, help="comma-separated deposition seeds")
    parser.add_argument("--times", default="",
                        help="comma-separated times (us): also the damage against the first "
                             "ensemble's at each")
    parser.add_argument("--figure", default="", help="also draw damage against time to this PNG")
    parser.add_argument("--at-surface", action="store_true",
                        help="compare only the runs that wear at the friction surface in every "
                             "ensemble (check 0 of tools/wear_geometry_study.py)")
    parser.add_argument("--friction-window", type=float, default=0.0,
                        help="also the mean friction over windows of this many us, and against "
                             "the first ensemble's per window")
    parser.add_argument("--friction-figure", default="",
                        help="with --friction-window, draw the window means to this PNG")
    parser.add_argument("ensembles", nargs="+", help="LABEL=DIR; the first is the reference")
    args = parser.parse_args()
    try:
        seeds = [int(s) for s in args.seeds.split(",")]
        times = [float(t) for t in args.times.split(",") if t]
    except ValueError as error:
        raise SystemExit(f"wear_control_table.py: --seeds '{args.seeds}' or --times "
                         f"'{args.times}': {error} (comma-separated numbers)")
    if args.friction_window < 0 or (args.friction_figure and not args.friction_window):
        raise SystemExit(f"wear_control_table.py: --friction-window '{args.friction_window:g}' "
                         "must be positive, and --friction-figure needs it")
    ensembles, kept = [], None
    for item in args.ensembles:
        label, _, folder = item.partition("=")
        runs = series_of(folder, seeds)
        if not runs:
            raise SystemExit(f"wear_control_table.py: no runs geometry-G-seed-S.h5 in '{folder}'")
        ensembles.append((label, runs))
        if args.at_surface:
            wearing = at_the_surface(folder, runs)
            torn = sorted(set(runs) - wearing)
            if torn:
                print(f"{label}: not at the friction surface: " +
                      ", ".join(f"seed {seed} G{geometry}" for seed, geometry in torn))
            kept = wearing if kept is None else kept & wearing
    if args.at_surface:
        if not kept:
            raise SystemExit("wear_control_table.py --at-surface: no run (seed and geometry) "
                             "wears at the friction surface in every ensemble")
        print(f"compared: the {len(kept)} runs at the friction surface in every ensemble\n")
        ensembles = [(label, {k: s for k, s in runs.items() if k in kept})
                     for label, runs in ensembles]

    print("| ensemble | runs | damage (± sd) | matrix–matrix | matrix–inclusion | "
          "inclusion–inclusion | mm − mi (± se) | mm ≥ mi | third-body discs |")
    print("|---|---|---|---|---|---|---|---|---|")
    finals_by_label = {label: finals(series) for label, series in ensembles}
    for label, runs in finals_by_label.items():
        column = {q: np.array([r[q] for r in runs.values()]) for q in QUANTITIES}
        excess = column["damage_matrix"] - column["damage_interface"]
        difference, error, _, _ = paired_statistics(excess)
        print(f"| {label} | {len(runs)} | {mean_and_spread(column['damage'], 3, '±')} | "
              f"{column['damage_matrix'].mean():.3f} | "
              f"{column['damage_interface'].mean():.3f} | {column['damage_inclusion'].mean():.3f} | "
              f"{signed_mean_and_error(difference, error, 3, '±')} | "
              f"{(excess >= 0).sum()} of {len(runs)} | "
              f"{column['third_body'].mean():.1f} |")

    print_against_reference(ensembles, {label: {k: r["damage"] for k, r in runs.items()}
                                        for label, runs in finals_by_label.items()}, "")
    for when in times:
        print_against_reference(ensembles, {label: damages_at(series, when)
                                            for label, series in ensembles}, f" at {when:g} us")
    if args.figure:
        draw_figure(ensembles, args.figure)
    if args.friction_window:
        windows, means = print_friction_windows(ensembles, args.friction_window)
        if args.friction_figure:
            draw_friction_figure(ensembles, windows, means, args.friction_figure)


if __name__ == "__main__":
    main()
