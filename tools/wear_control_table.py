#!/usr/bin/python3
"""Compares ensembles of the three-geometry wear study run with other options (controls).

Each DIR holds the runs of `tools/wear_geometry_study.py --out DIR --seeds S -- OPTIONS`
(geometry-G-seed-S.h5). Prints, per ensemble, the means over its runs of the final damage and
the damage per pair of phases, the run-by-run difference matrix-matrix - matrix-inclusion, and
the final damage against the first ensemble's on the same seed and geometry (a seed gives every
run the same deposited discs).

    tools/wear_control_table.py --seeds 1,2,3,4 "the paper's laws=wear-study" \\
        "no stiffness contrast=controls/contrast" ...
"""

import argparse
import os

import h5py
import numpy as np

from wear_geometry_study import output_of, paired_statistics

QUANTITIES = ("damage", "damage_matrix", "damage_interface", "damage_inclusion", "third_body")


def finals(folder, seeds):
    """{(seed, geometry): {quantity: final value}} of the finished runs in `folder`."""
    runs = {}
    for seed in seeds:
        for geometry in (1, 2, 3):
            path = output_of(folder, geometry, seed)
            if not os.path.exists(path):
                continue
            with h5py.File(path) as f:
                runs[(seed, geometry)] = {q: float(f["scene"][q][-1]) for q in QUANTITIES}
    return runs


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", required=True, help="comma-separated deposition seeds")
    parser.add_argument("ensembles", nargs="+", help="LABEL=DIR; the first is the reference")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    ensembles = []
    for item in args.ensembles:
        label, _, folder = item.partition("=")
        runs = finals(folder, seeds)
        if not runs:
            raise SystemExit(f"wear_control_table.py: no runs geometry-G-seed-S.h5 in '{folder}'")
        ensembles.append((label, runs))

    print("| ensemble | runs | damage (± sd) | matrix–matrix | matrix–inclusion | "
          "inclusion–inclusion | mm − mi (± se) | mm ≥ mi | third-body discs |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, runs in ensembles:
        column = {q: np.array([r[q] for r in runs.values()]) for q in QUANTITIES}
        excess = column["damage_matrix"] - column["damage_interface"]
        difference, error, _, _ = paired_statistics(excess)
        print(f"| {label} | {len(runs)} | {column['damage'].mean():.3f} ± "
              f"{column['damage'].std(ddof=1):.3f} | {column['damage_matrix'].mean():.3f} | "
              f"{column['damage_interface'].mean():.3f} | {column['damage_inclusion'].mean():.3f} | "
              f"{difference:+.3f} ± {error:.3f} | {(excess >= 0).sum()} of {len(runs)} | "
              f"{column['third_body'].mean():.1f} |")

    reference_label, reference = ensembles[0]
    print(f"\ndamage against '{reference_label}', run by run (same seed and geometry): "
          "mean ± standard error (positive in how many runs)")
    for label, runs in ensembles[1:]:
        shared = sorted(set(runs) & set(reference))
        if len(shared) < 2:
            continue
        change = [runs[k]["damage"] - reference[k]["damage"] for k in shared]
        difference, error, positive, verdict = paired_statistics(change)
        print(f"  {label:34s} {difference:+.3f} ± {error:.3f} ({positive} of {len(shared)} "
              f"positive; {verdict})")


if __name__ == "__main__":
    main()
