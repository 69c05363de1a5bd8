#!/usr/bin/python3
"""The scaled Fig. 5 study of issue 6 (paper section 3.1): runs the wear case with the three
files problems/scenes/wear/paper/fig05-*.opts (homogeneous model 1, C = 1e7 everywhere; homogeneous
model 2, C = 1e5 everywhere; the heterogeneous model, geometry 1 with C = 1e5 matrix and
interface and 1e7 between inclusion discs) on several depositions, scaled down as the geometry
study is, and prints the numbers behind the paper's findings and whether they hold:

  0. the sliding is taken at the friction surface (the geometry study's check 0);
  1. damage(homogeneous 1) < damage(homogeneous 2) < damage(heterogeneous) at the end
     ("the lower damage value was obtained for homogeneous model 1 ... The highest value was not
     obtained for homogeneous model 2 but for the heterogeneous model");
  2. every model's damage levels off ("a stabilization of the global damage curve can be
     observed for all models"): growth over the last quarter below 1/4 of the first half's.

    tools/wear_fig5_study.py --seeds 1,2,3 [--out DIR] [-- extra run options]
    tools/wear_fig5_study.py --print-commands --seeds ... [...]   # to run them in parallel
    tools/wear_fig5_study.py --reuse --seeds ... [...]            # then the checks on their files
"""

import argparse
import os
import subprocess
import sys

from wear_geometry_study import (damage_growth, levels_off, mean_and_spread, paired_difference,
                                 paper_run_command, where_sliding_is_taken)
from wear_run_file import scene_series

MODELS = ("homogeneous-1", "homogeneous-2", "heterogeneous")  # the paper's order of damage


def output_of(out, model, seed):
    return os.path.join(out, f"{model}-seed-{seed}.h5")


def command_of(delassus, model, out, extra, seed):
    return paper_run_command(delassus, f"fig05-{model}", extra, seed, output_of(out, model, seed))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--delassus", default="build/delassus")
    parser.add_argument("--out", default="wear-fig5")
    parser.add_argument("--reuse", action="store_true", help="read the runs' files in DIR")
    parser.add_argument("--print-commands", action="store_true",
                        help="print the run commands (to run them in parallel) and stop")
    parser.add_argument("--seeds", required=True, help="comma-separated deposition seeds")
    parser.add_argument("extra", nargs="*")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    os.makedirs(args.out, exist_ok=True)
    commands = {(m, s): command_of(args.delassus, m, args.out, args.extra, s)
                for s in seeds for m in MODELS}
    if args.print_commands:
        for command in commands.values():
            print(" ".join(command))
        return
    if not args.reuse:
        for command in commands.values():
            print("$", " ".join(command), flush=True)
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                sys.exit(f"run failed ({done.returncode}): {done.stderr}")

    print("seed  model           damage  growth(1st half)  growth(last qtr)  carried at mid-height")
    final, levelled, ordered, at_surface = {}, [], 0, []
    for s in seeds:
        for m in MODELS:
            path = output_of(args.out, m, s)
            damage = scene_series(path, ("damage",))["damage"]
            first_half, last_quarter = damage_growth(damage)
            levelled.append(levels_off(damage))
            middle, verdict, _ = where_sliding_is_taken(path)
            at_surface.append(verdict == "at the friction surface")
            final[(m, s)] = damage[-1]
            print(f"{s:4d}  {m:14s}  {damage[-1]:.4f}  {first_half:16.4f}  {last_quarter:16.4f}"
                  f"  {middle:.2f} ({verdict})")
        ordered += final[(MODELS[0], s)] < final[(MODELS[1], s)] < final[(MODELS[2], s)]
    several = len(seeds) > 1  # one deposition has values, not a mean and a spread
    print("\nmean +- standard deviation of the final damage:" if several else
          "\nthe final damage (one deposition):")
    for m in MODELS:
        print(f"  {m:14s}  " + mean_and_spread([final[(m, s)] for s in seeds]))
    print("differences paired by deposition: mean +- standard error (positive in how many seeds)")
    for a, b in ((0, 1), (1, 2), (0, 2)):
        paired = [final[(MODELS[b], s)] - final[(MODELS[a], s)] for s in seeds]
        print(f"damage({MODELS[b]}) - damage({MODELS[a]}) = " + paired_difference(paired))
    print(f"\n{sum(at_surface)} of {len(at_surface)} runs take the sliding at the friction surface")
    print(("holds     " if all(at_surface) else "DOES NOT  ") +
          "0. the sliding is taken at the friction surface, every run")
    print(("holds     " if ordered == len(seeds) else "DOES NOT  ") +
          f"1. damage homogeneous 1 < homogeneous 2 < heterogeneous ({ordered} of {len(seeds)} seeds)")
    print(("holds     " if all(levelled) else "DOES NOT  ") +
          f"2. damage levels off (last-quarter growth < 1/4 of the first half's), "
          f"{sum(levelled)} of {len(levelled)} runs")


if __name__ == "__main__":
    main()
