#!/usr/bin/python3
"""The scaled three-geometry study of issue 6 (paper section 3.2, Figs. 8-11): runs the wear case
for geometries 1 (mixed), 2 (short) and 3 (long inclusions) with the options of
problems/scenes/wear/paper/fig08-11-geometry-G.opts except the size and duration (given here, scaled
down), then prints the numbers behind each of the paper's findings and whether it holds, after
a check that the run is the paper's kind of wear at all:

  0. the sliding is taken at the friction surface: the upper half of the sample stays under the
     upper body (a sample carried whole by the lower body tears under the upper body instead);
  1. damage(G2) < damage(G1) < damage(G3) at the end, damage = 1 - beta (eq. 8; the paper's
     "beta_G2 < beta_G1 < beta_G3" is written with its beta read as damage, section 3.2);
  2. damage reaches a plateau: its growth over the last quarter is small next to the first half's;
  3. matrix-matrix bonds break most and inclusion-inclusion bonds least;
  4. the steady friction (mean mu over the last quarter) is the same for the three geometries;
  5. mu starts near the first-body q/p and ends near the third-body q/p.

    tools/wear_geometry_study.py [--delassus build/delassus] [--out DIR] [-- extra run options]
    tools/wear_geometry_study.py --print-commands [...]   # the runs, to start them in parallel
    tools/wear_geometry_study.py --reuse [...]            # then the checks on their files
    tools/wear_geometry_study.py --checkpoint-every N [...]  # each run checkpoints every N steps;
                                                          # --reuse reads those of runs going on
    tools/wear_geometry_study.py --seeds 1,2,3 [...]      # an ensemble: each geometry per seed
    tools/wear_geometry_study.py --figure F.png [...]     # also damage(t) per seed (Fig. 8)
    tools/wear_geometry_study.py --times 40,70 [...]      # also the damage and ranking then
    tools/wear_geometry_study.py --fronts [...]           # also beta_i by final height (the front)

A run breaks its bonds one by one and is chaotic: the default run's damage at 0.15 us moves from
0.53 to 0.41 when only the sparse LU package changes. One run per geometry cannot rank them, so
with --seeds each geometry is run on several depositions (-wear_seed) and the checks are also made
on the ensemble: mean and standard deviation per geometry, the ranking in each seed, and whether
the mean differences exceed their standard errors.
"""

import argparse
import functools
import os
import subprocess
import sys

import numpy as np

from wear_run_file import (checkpoint_names, damage_at, open_run, run_text, scene_series,
                           wear_phases)

# The paired differences reported, as (a, b) for damage(Gb) - damage(Ga): G1 - G2, G3 - G1, G3 - G2.
GEOMETRY_PAIRS = ((2, 1), (1, 3), (2, 3))
GEOMETRY_NAMES = {1: "G1 mixed", 2: "G2 short", 3: "G3 long"}  # legends and table rows

MU_GAP = 0.05  # checks 5a and 5b: how near mu must come to a q/p

SCALED = ["-wear_length", "20", "-wear_height", "10", "-steps", "1500"]  # override after --  # P stays 10 MPa: F = P L t


def output_of(out, geometry, seed):
    name = f"geometry-{geometry}.h5" if seed is None else f"geometry-{geometry}-seed-{seed}.h5"
    return os.path.join(out, name)


def paper_run_command(delassus, options_name, extra, seed, output):
    """`delassus run` of problems/scenes/wear/paper/<options_name>.opts, scaled (SCALED, then `extra`),
    on deposition `seed` without figures (None: the default deposition, with them)."""
    options_file = os.path.join(os.path.dirname(__file__), "..", "problems", "wear", "paper",
                                f"{options_name}.opts")
    seeded = [] if seed is None else ["-wear_seed", str(seed), "-wear_figures", "0"]
    return [delassus, "run", "-scene", "wear", "-options_file", options_file] + SCALED + \
        extra + seeded + ["-output", output]


def command_of(delassus, geometry, out, extra, seed=None, checkpoint_every=0):
    """The run of one geometry; with `checkpoint_every` it writes the checkpoint that open_run
    reads while it goes on (RUN.checkpoint.h5 beside RUN.h5)."""
    output = output_of(out, geometry, seed)
    if checkpoint_every:
        extra = extra + ["-checkpoint", checkpoint_names(output)[0],
                         "-checkpoint_every", str(checkpoint_every)]
    return paper_run_command(delassus, f"fig08-11-geometry-{geometry}", extra, seed, output)


def damage_growth(damage):
    """Growth of a damage series over its first half and over its last quarter."""
    n = len(damage)
    return damage[n // 2] - damage[0], damage[-1] - damage[3 * n // 4]


def levels_off(damage):
    """The plateau check: last-quarter growth below a quarter of the first half's."""
    first_half, last_quarter = damage_growth(damage)
    return last_quarter < 0.25 * first_half


def run(delassus, geometry, out, extra, reuse=False, seed=None, checkpoint_every=0):
    path = output_of(out, geometry, seed)
    if reuse:  # the runs were made before (e.g. in parallel, with the same options), or go on
        return scene_series(path)
    command = command_of(delassus, geometry, out, extra, seed, checkpoint_every)
    print("$", " ".join(command), flush=True)
    done = subprocess.run(command, capture_output=True, text=True)
    summary = [line for line in done.stdout.splitlines() if not line.startswith("  step")]
    print("\n".join(summary), flush=True)
    if done.returncode != 0:
        sys.exit(f"run failed ({done.returncode}): {done.stderr}")
    return scene_series(path)


def check(series):
    """Prints the table of one set of three runs and the checks; returns the final values."""
    print("\ngeometry  damage  mm      mi      ii      growth(1st half)  growth(last qtr)  "
          "mu(last qtr)  mu(first 10%)  qp1(first 10%)  qp3(last qtr)  third-body um  "
          "slip m/s(last qtr)")
    final = {}
    for g, s in series.items():
        n = len(s["damage"])
        quarter, tenth = 3 * n // 4, max(1, n // 10)
        first_half, last_quarter = damage_growth(s["damage"])
        final[g] = s["damage"][-1]
        mu_end = np.nanmean(s["friction"][quarter:])
        # Where the sliding goes: V at the friction surface (the sample stays put) or 0 (the
        # lower body drags the sample and the motion is taken inside it). Older files lack it.
        slip = s.get("friction_surface_slip")
        slip_end = np.mean(slip[quarter:]) if slip is not None else float("nan")
        print(f"G{g}        {s['damage'][-1]:.4f}  {s['damage_matrix'][-1]:.4f}  "
              f"{s['damage_interface'][-1]:.4f}  {s['damage_inclusion'][-1]:.4f}  "
              f"{first_half:.4f}            "
              f"{last_quarter:.4f}            {mu_end:.4f}        "
              f"{np.nanmean(s['friction'][:tenth]):.4f}         "
              f"{np.nanmean(s['first_body_qp'][:tenth]):.4f}          "
              f"{np.nanmean(s['third_body_qp'][quarter:]) if np.any(np.isfinite(s['third_body_qp'][quarter:])) else float('nan'):.4f}         "
              f"{s['third_body_thickness'][-1]:.4f}        {slip_end:.4f}")
    checks = []
    checks.append(("1. damage G2 < G1 < G3 at the end", final[2] < final[1] < final[3]))
    plateaus = {g: levels_off(s["damage"]) for g, s in series.items()}
    checks.append(("2. plateau: last-quarter growth < 1/4 of the first half's, every geometry",
                   all(plateaus.values())))
    least = all(s["damage_inclusion"][-1] < min(s["damage_matrix"][-1], s["damage_interface"][-1])
                for s in series.values())
    most = all(s["damage_matrix"][-1] >= s["damage_interface"][-1] for s in series.values())
    checks.append(("3a. inclusion-inclusion bonds break least, every geometry", least))
    checks.append(("3b. matrix-matrix bonds break most (>= matrix-inclusion), every geometry", most))
    mus = [np.nanmean(s["friction"][3 * len(s["friction"]) // 4:]) for s in series.values()]
    checks.append((f"4. steady mu equal within 20 % (spread {(max(mus) - min(mus)) / np.mean(mus):.2f})",
                   (max(mus) - min(mus)) / np.mean(mus) < 0.2))
    starts, ends = [], []
    for s in series.values():
        n = len(s["friction"])
        starts.append(abs(np.nanmean(s["friction"][: max(1, n // 10)]) -
                          np.nanmean(s["first_body_qp"][: max(1, n // 10)])))
        tail = s["third_body_qp"][3 * n // 4:]
        ends.append(abs(np.nanmean(s["friction"][3 * n // 4:]) - np.nanmean(tail))
                    if np.any(np.isfinite(tail)) else np.inf)
    checks.append((f"5a. mu within {MU_GAP} of the first-body q/p over the first tenth "
                   f"(differences {', '.join(f'{d:.3f}' for d in starts)})", max(starts) < MU_GAP))
    checks.append((f"5b. mu within {MU_GAP} of the third-body q/p over the last quarter "
                   f"(differences {', '.join(f'{d:.3f}' for d in ends)})", max(ends) < MU_GAP))
    print()
    for text, ok in checks:
        print(("holds     " if ok else "DOES NOT  ") + text)
    return {g: {"damage": s["damage"][-1], "mm": s["damage_matrix"][-1],
                "mi": s["damage_interface"][-1], "ii": s["damage_inclusion"][-1],
                "mu": np.nanmean(s["friction"][3 * len(s["friction"]) // 4:]),
                "plateau": plateaus[g], "mu_start_gap": start, "mu_end_gap": end}
            for (g, s), start, end in zip(series.items(), starts, ends)}


def paired_statistics(values):
    """Of per-run differences: mean, standard error, how many are positive, and the verdict."""
    values = np.asarray(values)
    n = len(values)
    if n < 2:  # one difference has no spread to judge it by: say so rather than print "+- inf"
        return values.mean(), float("nan"), int((values > 0).sum()), "one run, no standard error"
    error = values.std(ddof=1) / np.sqrt(n)
    verdict = "significant" if abs(values.mean()) > 2 * error else "within 2 standard errors"
    return values.mean(), error, int((values > 0).sum()), verdict


def signed_mean_and_error(mean, error, digits=4, plus_minus="+-"):
    """'+mean +- error' of paired_statistics; the mean alone when one run gives no error."""
    spread = f" {plus_minus} {error:.{digits}f}" if np.isfinite(error) else ""
    return f"{mean:+.{digits}f}{spread}"


def paired_difference(values):
    """'mean +- standard error (k of n positive; verdict)' of per-seed differences."""
    mean, error, positive, verdict = paired_statistics(values)
    return (signed_mean_and_error(mean, error) +
            f" ({positive} of {len(values)} positive; {verdict})")


def print_geometry_differences(finals, seeds):
    """The damage differences between geometries, paired by deposition, over the seeds given."""
    for a, b in GEOMETRY_PAIRS:
        paired = np.array([finals[s][b]["damage"] - finals[s][a]["damage"] for s in seeds])
        print(f"damage(G{b}) - damage(G{a}) = " + paired_difference(paired))


def mean_and_spread(values, digits=4, plus_minus="+-"):
    """'mean +- standard deviation' of several values; one value alone, as it has no spread."""
    values = np.asarray(values)
    if len(values) < 2:
        return f"{values.mean():.{digits}f}"
    return f"{values.mean():.{digits}f} {plus_minus} {values.std(ddof=1):.{digits}f}"


def check_ensemble(finals):
    """finals: {seed: {geometry: {quantity: value}}}. Mean, standard deviation, ranking per seed."""
    seeds = sorted(finals)
    several = len(seeds) > 1  # one deposition has values, not a mean and a spread
    listed = ", ".join(map(str, seeds))
    print(f"\nensemble of {len(seeds)} depositions (seeds {listed}): mean +- standard deviation "
          "at the end" if several else f"\none deposition (seed {listed}): values at the end")
    width = 17 if several else 8
    print("geometry  " + "".join(f"{q:{width}s}" for q in ("damage", "mm", "mi", "ii"))
          + "mu(last qtr)")
    for g in (1, 2, 3):
        print(f"G{g}        " + "  ".join(mean_and_spread([finals[s][g][q] for s in seeds])
                                          for q in ("damage", "mm", "mi", "ii", "mu")))
    ranked = sum(finals[s][2]["damage"] < finals[s][1]["damage"] < finals[s][3]["damage"]
                 for s in seeds)
    print(f"\nG2 < G1 < G3 in {ranked} of {len(seeds)} seeds")
    # A seed gives the three geometries the same deposited and compacted discs (only the phases
    # and so the bonds' stiffnesses differ), so the geometries are compared seed by seed: the
    # mean of the paired differences and its standard error.
    print("differences paired by deposition: mean +- standard error (positive in how many seeds)")
    print_geometry_differences(finals, seeds)
    for g in (1, 2, 3):
        paired = np.array([finals[s][g]["mm"] - finals[s][g]["mi"] for s in seeds])
        print(f"G{g}: damage(mm) - damage(mi) = " + paired_difference(paired))
    mm_most = all(finals[s][g]["mm"] >= finals[s][g]["mi"] for s in seeds for g in (1, 2, 3))
    ii_least = all(finals[s][g]["ii"] < min(finals[s][g]["mm"], finals[s][g]["mi"])
                   for s in seeds for g in (1, 2, 3))
    print(("holds     " if ii_least else "DOES NOT  ") + "3a. inclusion-inclusion least, every run")
    print(("holds     " if mm_most else "DOES NOT  ") + "3b. matrix-matrix most, every run")
    means = [np.mean([finals[s][g]["mu"] for s in seeds]) for g in (1, 2, 3)]
    spread = (max(means) - min(means)) / np.mean(means)
    print(("holds     " if spread < 0.2 else "DOES NOT  ") +
          f"4. steady mu (ensemble means) equal within 20 % (spread {spread:.2f})")
    runs = [finals[s][g] for s in seeds for g in (1, 2, 3)]
    for name, holds in (
            ("2. plateau (last-quarter growth < 1/4 of the first half's)",
             [r["plateau"] for r in runs]),
            (f"5a. mu within {MU_GAP} of the first-body q/p over the first tenth",
             [r["mu_start_gap"] < MU_GAP for r in runs]),
            (f"5b. mu within {MU_GAP} of the third-body q/p over the last quarter",
             [r["mu_end_gap"] < MU_GAP for r in runs])):
        print(("holds     " if all(holds) else "DOES NOT  ") +
              f"{name}: {sum(holds)} of {len(holds)} runs")
    for key, part in (("mu_start_gap", "5a"), ("mu_end_gap", "5b")):
        gaps = np.array([r[key] for r in runs])
        print(f"          {part} differences: median {np.median(gaps):.3f}, largest {gaps.max():.3f}")


def print_damage_at_times(series_by_seed, times):
    """Damage per seed and geometry at each of `times` (us), and the paired differences there:
    how the ranking evolves along runs carried on from checkpoints."""
    seeds = sorted(series_by_seed)
    shortest = min(series[g]["time"][-1] for series in series_by_seed.values() for g in (1, 2, 3))
    for when in times:
        if when > shortest + 1e-9:
            print(f"\nat t = {when:g} us: not reached by every run (shortest {shortest:g} us)")
            continue
        at = {seed: {g: {"damage": damage_at(series[g], when)} for g in (1, 2, 3)}
              for seed, series in series_by_seed.items()}
        print(f"\nat t = {when:g} us, damage G1 / G2 / G3: " + "; ".join(
            f"seed {seed} " + " / ".join(f"{at[seed][g]['damage']:.3f}" for g in (1, 2, 3))
            for seed in seeds))
        if len(seeds) > 1:
            print_geometry_differences(at, seeds)


CLASSES = ("mm", "mi", "ii", "upper")  # the order of /scene/bonds_per_class


def damage_shares(scene):
    """Each bond class's share of the global damage at the end (eq. 8 is the count-weighted mean
    of the classes): n_k damage_k / n for matrix-matrix, matrix-inclusion, inclusion-inclusion,
    and the sample-upper body bonds (the rest of the damage, as they have no series). None for
    run files older than /scene/bonds_per_class."""
    if "bonds_per_class" not in scene:
        return None
    counts = scene["bonds_per_class"]
    total = counts.sum()
    shares = {k: counts[i] * scene[name][-1] / total for i, (k, name) in enumerate(
        zip(CLASSES[:3], ("damage_matrix", "damage_interface", "damage_inclusion")))}
    # + 0.0: a rounding residue of -1e-17 is printed as 0, not -0.
    shares["upper"] = float(np.round(scene["damage"][-1] - sum(shares.values()), 12)) + 0.0
    return shares, counts / total


def print_damage_shares(series_by_seed):
    """Per run, each bond class's fraction of the bonds and its share of the final damage; then,
    paired by deposition, which classes make the differences between the geometries."""
    shares = {}
    print("\nbond classes: fraction of the bonds at t = 0 / share of the final damage "
          "(mm, mi, ii, sample-upper body)")
    for seed, series in series_by_seed.items():
        for g in (1, 2, 3):
            found = damage_shares(series[g])
            if found is None:
                print("  (run files without /scene/bonds_per_class: no shares)")
                return
            shares[(seed, g)], fractions = found
            print(f"  seed {seed} G{g}: " + ", ".join(
                f"{k} {fractions[i]:.3f} / {shares[(seed, g)][k]:.4f}"
                for i, k in enumerate(CLASSES)))
    seeds = sorted(series_by_seed)
    if len(seeds) < 2:
        return
    print("differences of the shares, paired by deposition:")
    for a, b in GEOMETRY_PAIRS:
        print(f"  G{b} - G{a}: " + "; ".join(
            f"{k} " + paired_difference([shares[(s, b)][k] - shares[(s, a)][k] for s in seeds])
            for k in CLASSES[:2]))


@functools.lru_cache(maxsize=None)  # read once: check 0, its intervals and both height tables use it
def end_state(path):
    """The sample discs of a run file: inclusion (1) or matrix (0), height at t = 0 and at the end
    (um; y = 0 is the floor, the tops of the lower body's discs), 1 - beta_i at
    the end (eq. 7), and how far each was carried in x, as a fraction of the lower body's sliding
    (0: stayed under the upper body, whose x is fixed; 1: moved with the lower body). Also, per
    snapshot, the time, the lower body's x and the discs' x, for the carried fraction between
    snapshots. A checkpoint's end is its last snapshot (said on stderr when the time series go
    further)."""
    with open_run(path) as f:
        snapshots = [f["snapshots"][n] for n in sorted(f["snapshots"])]
        first, last = snapshots[0], snapshots[-1]
        if "contactor_adhesion" not in last:
            raise SystemExit(f"{path}: no snapshot with beta_i yet (only t = 0): the checks on "
                             "the discs need one")
        last_time, series_end = float(last.attrs["time"]), float(f["scene"]["time"][-1])
        if series_end - last_time > 1e-9 * max(1.0, series_end):
            print(f"{path}: the discs are read at the last snapshot, t = {last_time:g} us "
                  f"(the time series go on to {series_end:g} us)", file=sys.stderr)
        phases = first["contactor_phases"][:]
        bodies = first["contactor_bodies"][:]
        phase = wear_phases(f)
        lower = bodies[phases == phase["lower_body"]][0]
        sample = np.isin(phases, [phase["matrix"], phase["inclusion"]])
        lower_x = np.array([s["positions"][lower, 0] for s in snapshots])
        sample_x = np.array([s["contactor_centres"][sample, 0] for s in snapshots])
        sliding = lower_x[-1] - lower_x[0]
        carried = sample_x[-1] - sample_x[0]
        return {"inclusion": (phases[sample] == phase["inclusion"]).astype(int),
                "height": first["contactor_centres"][sample, 1],
                "final_height": last["contactor_centres"][sample, 1],
                "lost": 1.0 - last["contactor_adhesion"][sample],
                "carried": carried / sliding if sliding != 0 else np.full(sample.sum(), np.nan),
                "times": np.array([float(s.attrs.get("time", np.nan)) for s in snapshots]),
                "lower_x": lower_x, "x": sample_x}


def band_of(height, bands):
    """Band 0 .. bands - 1 of each disc by its height at t = 0 in the sample's height range."""
    low, high = height.min(), height.max()
    return np.minimum(((height - low) / (high - low) * bands).astype(int), bands - 1)


def mid_height(band, bands):
    """The discs of the two middle bands (tenths 4 and 5 of ten): where check 0 reads the sliding."""
    return (band == bands // 2 - 1) | (band == bands // 2)


def where_sliding_is_taken(path, bands=10):
    """Where a run takes the sliding, from the mean carried fraction by tenth of height at t = 0
    (0 at the friction surface): returns the fraction at mid-height (tenths 4 and 5), the verdict
    ("at the friction surface" below 1/3: the upper half stays under the upper body; "under the
    upper body" above 2/3: the lower body carries the lower half along and the sample tears at
    its top, which is not the paper's wear; "through the sample" between), and the pair of
    adjacent tenths across which the fraction drops most, with the fractions below and above."""
    discs = end_state(path)
    band = band_of(discs["height"], bands)
    carried = np.array([np.mean(discs["carried"][band == k]) for k in range(bands)])
    middle = float(np.mean(discs["carried"][mid_height(band, bands)]))
    verdict = ("at the friction surface" if middle < 1 / 3 else
               "under the upper body" if middle > 2 / 3 else "through the sample")
    k = int(np.argmax(carried[:-1] - carried[1:]))
    return middle, verdict, (k, carried[k], carried[k + 1])


def sliding_by_interval(path, bands=10):
    """When a run starts to tear: between consecutive snapshots, the mean distance the sample's
    discs at mid-height (tenths 4 and 5 of the height at t = 0) moved in x over the lower body's
    sliding then. Returns [(time at the interval's end, fraction)]: 0 while the sliding is taken
    at the friction surface, near 1 once the lower body carries the sample's lower half along,
    above 1 when the band lurches further than the lower body (released shear, a collapse)."""
    discs = end_state(path)
    middle = mid_height(band_of(discs["height"], bands), bands)
    sliding = np.diff(discs["lower_x"])
    moved = np.diff(discs["x"][:, middle], axis=0).mean(axis=1)
    return [(float(t), float(m / d) if d != 0 else float("nan"))
            for t, m, d in zip(discs["times"][1:], moved, sliding)]


def report_sliding(paths_by_geometry, bands=10):
    """Prints where each run takes the sliding and check 0; returns whether all are at the surface."""
    print("\nwhere the sliding is taken (carried fraction at mid-height; steepest drop between tenths):")
    verdicts = []
    for g, path in paths_by_geometry.items():
        middle, verdict, (k, below, above) = where_sliding_is_taken(path, bands)
        verdicts.append(verdict)
        print(f"  G{g}: {middle:.2f}, {verdict}; steepest between tenths {k} and {k + 1} "
              f"({below:.2f} -> {above:.2f}); by snapshot interval " +
              ", ".join(f"{f:.2f} to {t:g} us" for t, f in sliding_by_interval(path, bands)))
    at_surface = all(v == "at the friction surface" for v in verdicts)
    print(("holds     " if at_surface else "DOES NOT  ") +
          "0. the sliding is taken at the friction surface (carried fraction at mid-height "
          "< 1/3), every geometry")
    return at_surface


def damage_by_height(paths, fifths=5):
    """Prints 1 - beta_i (eq. 7) at the end of the runs, matrix and inclusion discs apart, by
    their height at t = 0 in fifths of the sample (0: at the friction surface)."""
    lost = {(inclusion, k): [] for inclusion in (0, 1) for k in range(fifths)}
    for path in paths:
        discs = end_state(path)
        for inclusion, k, value in zip(discs["inclusion"], band_of(discs["height"], fifths),
                                       discs["lost"]):
            lost[(inclusion, k)].append(value)
    print(f"\n1 - beta_i at the end by height at t = 0 ({len(paths)} runs; fifth 0 at the friction "
          "surface): matrix discs | inclusion discs")
    for k in range(fifths):
        cells = [f"{np.mean(lost[(p, k)]):.3f} (n = {len(lost[(p, k)])})" if lost[(p, k)]
                 else "-" for p in (0, 1)]
        print(f"  fifth {k}: {cells[0]:>18}  | {cells[1]:>18}")


def sheared_layer(paths_by_geometry, bands=10):
    """Per geometry, by height at t = 0 in tenths of the sample (0: the friction surface): 1 - beta_i
    and the fraction of the sliding each disc was carried, matrix and inclusion discs apart (means
    over the runs given). Where the motion is accommodated and whether inclusions travel with it."""
    for g, paths in paths_by_geometry.items():
        cells = {}
        for path in paths:
            discs = end_state(path)
            for inclusion, k, lost, carried in zip(discs["inclusion"],
                                                   band_of(discs["height"], bands), discs["lost"],
                                                   discs["carried"]):
                cells.setdefault((inclusion, k), []).append((lost, carried))
        print(f"\nG{g} ({len(paths)} run{'s' * (len(paths) > 1)}), by height at t = 0 in tenths "
              "(0: friction surface): 1 - beta_i / carried fraction of the sliding")
        print("  tenth  matrix              inclusions")
        for k in range(bands):
            row = [f"{np.mean([c[0] for c in cells[(p, k)]]):.2f} / "
                   f"{np.mean([c[1] for c in cells[(p, k)]]):.2f} (n {len(cells[(p, k)]):>3})"
                   if (p, k) in cells else "-" for p in (0, 1)]
            print(f"  {k:>5}  {row[0]:<18}  {row[1]}")


def worn_front(paths_by_geometry, part_bonded=(0.1, 0.9)):
    """Per geometry, by 1 um band of the discs' height at the end (not at t = 0: the worn discs
    have moved), the mean beta_i (eq. 7) of the sample's discs, matrix and inclusions together,
    and the fraction of them part-bonded (part_bonded[0] < beta_i < part_bonded[1]): how sharp
    the worn front is and how high it reaches. Means over the runs given."""
    print(f"\nworn front: mean beta_i / fraction part-bonded ({part_bonded[0]:g} < beta_i < "
          f"{part_bonded[1]:g}) of the sample discs by 1 um band of their height at the end "
          f"(means over {len(next(iter(paths_by_geometry.values())))} run(s) per geometry)")
    cells = {}
    for g, paths in paths_by_geometry.items():
        for path in paths:
            discs = end_state(path)
            kept = 1.0 - discs["lost"]
            for k, value in zip(np.floor(discs["final_height"]).astype(int), kept):
                cells.setdefault((g, k), []).append(value)
    geometries = list(paths_by_geometry)
    low, high = part_bonded
    print(("  band (um)  " + "".join(f"G{g:<20}" for g in geometries)).rstrip())
    for k in range(min(k for _, k in cells), max(k for _, k in cells) + 1):
        row = []
        for g in geometries:
            values = np.array(cells.get((g, k), []))
            if len(values) == 0:
                row.append("-")
                continue
            part = np.mean((values > low) & (values < high))
            row.append(f"{values.mean():.2f} / {part:.2f} (n {len(values):>3})")
        print((f"  {k:>3}-{k + 1:<3}    " + "".join(f"{cell:<21}" for cell in row)).rstrip())


def is_option(word):
    """An option's name (-x), not a value (a negative number such as -1 or -.5e3 is a value)."""
    try:
        float(word)
        return False
    except ValueError:
        return word.startswith("-")


def shared_options(path):
    """The options a run file's /run command holds, less those that differ between the runs of a
    study (file names, seed, geometry, restarts) or along one (-steps: a restarted run keeps
    the command of its first piece)."""
    with open_run(path) as f:
        words = run_text(f, "command").split()
    own = {"-output", "-wear_seed", "-wear_geometry", "-restart", "-checkpoint",
           "-checkpoint_every", "-wear_figures", "-steps"}
    kept, k = [], 0
    while k < len(words):
        takes_value = k + 1 < len(words) and not is_option(words[k + 1])
        if words[k] not in own:
            kept += words[k:k + 1 + takes_value]
        k += 1 + takes_value
    return " ".join(kept)


def draw_damage_figure(series_by_seed, path, note):
    """The paper's Fig. 8 from the study's runs: global damage 1 - beta (eq. 8) against time for
    the three geometries, one panel per deposition. `note` (the runs' options) heads it."""
    import textwrap

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    seeds = list(series_by_seed)
    columns = min(len(seeds), 2)
    rows = (len(seeds) + columns - 1) // columns
    figure, axes = plt.subplots(rows, columns, figsize=(5.5 * columns, 3.6 * rows), squeeze=False,
                                sharex=True, sharey=True)
    for axis, seed in zip(axes.flat, seeds):
        for g, label in GEOMETRY_NAMES.items():
            s = series_by_seed[seed][g]
            axis.plot(s["time"], s["damage"], label=label)
        axis.set_title("one deposition" if seed is None else f"seed {seed}", fontsize=9)
        axis.grid(alpha=0.3)
    for axis in axes.flat[len(seeds):]:
        axis.set_visible(False)
    for axis in axes[-1, :]:
        axis.set_xlabel("time (µs)")
    for axis in axes[:, 0]:
        axis.set_ylabel("damage 1 - β")
    axes[0, 0].legend(fontsize=8)
    figure.suptitle("\n".join(textwrap.wrap(note, 40 + 55 * columns)), fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    print(f"wrote {path}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--delassus", default="build/delassus")
    parser.add_argument("--out", default="wear-study")
    parser.add_argument("--reuse", action="store_true",
                        help="read DIR/geometry-G.h5 of earlier runs instead of running (or, "
                             "where that is missing, the output so far in its checkpoint "
                             "DIR/geometry-G.checkpoint.h5 or -interrupted.checkpoint.h5)")
    parser.add_argument("--checkpoint-every", type=int, default=0, metavar="N",
                        help="each run writes DIR/geometry-G.checkpoint.h5 every N steps")
    parser.add_argument("--print-commands", action="store_true",
                        help="print the three run commands (to run them in parallel) and stop")
    parser.add_argument("--seeds", default="",
                        help="comma-separated deposition seeds: an ensemble of 3 runs per seed")
    parser.add_argument("--figure", default="",
                        help="also draw damage against time, the three geometries per seed, to "
                             "this PNG (the paper's Fig. 8)")
    parser.add_argument("--times", default="",
                        help="comma-separated times (us): also print the damage of every run "
                             "and the paired differences at each")
    parser.add_argument("--fronts", action="store_true",
                        help="also print the worn front: mean beta_i of the sample discs by 1 um "
                             "band of their height at the end, per geometry")
    parser.add_argument("extra", nargs="*")
    args = parser.parse_args()
    try:
        times = [float(t) for t in args.times.split(",") if t]
    except ValueError:
        parser.error(f"--times {args.times}: must be comma-separated numbers (us)")
    if args.checkpoint_every < 0:
        parser.error(f"--checkpoint-every {args.checkpoint_every}: must be >= 0 (0: none)")
    os.makedirs(args.out, exist_ok=True)
    seeds = [int(s) for s in args.seeds.split(",") if s] or [None]
    if args.print_commands:
        for seed in seeds:
            for g in (1, 2, 3):
                print(" ".join(command_of(args.delassus, g, args.out, args.extra, seed,
                                          args.checkpoint_every)))
        return
    finals, at_surface, series_by_seed = {}, {}, {}
    for seed in seeds:
        if seed is not None:
            print(f"\n=== seed {seed}")
        series = {g: run(args.delassus, g, args.out, args.extra, args.reuse, seed,
                         args.checkpoint_every) for g in (1, 2, 3)}
        series_by_seed[seed] = series
        finals[seed] = check(series)
        at_surface[seed] = report_sliding({g: output_of(args.out, g, seed) for g in (1, 2, 3)})
    if seeds != [None]:
        check_ensemble(finals)
        wearing = [seed for seed in seeds if at_surface[seed]]
        print(f"\nthe sliding is taken at the friction surface in all three geometries in "
              f"{len(wearing)} of {len(seeds)} seeds ({', '.join(map(str, wearing)) or 'none'})")
        if 1 < len(wearing) < len(seeds):
            print("differences paired by deposition over those seeds only:")
            print_geometry_differences(finals, wearing)
        damage_by_height([output_of(args.out, g, seed) for seed in seeds for g in (1, 2, 3)])
    paths_by_geometry = {g: [output_of(args.out, g, seed) for seed in seeds] for g in (1, 2, 3)}
    sheared_layer(paths_by_geometry)
    print_damage_shares(series_by_seed)
    if args.fronts:
        worn_front(paths_by_geometry)
    if times:
        print_damage_at_times(series_by_seed, times)
    if args.figure:
        draw_damage_figure(series_by_seed, args.figure,
                           shared_options(output_of(args.out, 1, seeds[0])))


if __name__ == "__main__":
    main()
