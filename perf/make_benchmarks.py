#!/usr/bin/python3
"""Regenerates docs/benchmarks.md, its charts (docs/figures/bench-*.png) and tables in one command.

    perf/make_benchmarks.py [--build build] [--scratch DIR] [--max-time 1] [--out docs/benchmarks.md]
    perf/make_benchmarks.py --scratch DIR --reuse     # the page and charts again from DIR's CSVs

Run from the repository root, after building `delassus` and `delassus_benchmark` in --build.
Steps (each timed, the times go into the page):
  1. contact problems dumped from validation runs into the scratch folder (never the repo):
     `delassus run -scene packing -steps 60 -cs_dump_steps 20:60:20` and
     `delassus run -scene wear -steps 40 -cs_dump_steps 10:40:10`;
  2. `delassus_benchmark` on the fclib files of ../shared/data/fclib, those dumps and the
     generated stress families (perf/benchmark_families.hpp), every option set, tolerance 1e-8,
     --max-time seconds per solve -> summary and history CSV in the scratch folder;
  3. the wear case, 100 steps, at -cs_tol 1e-2 ... 1e-8: final damage, mean friction, wall time;
  4. perf/peer_table.py (ours against Siconos, docs/benchmarks-peer.md) if it exists, and
     perf/storage_table.py (NSGS's storage modes, docs/benchmarks-storage.md);
  5. perf/benchmark_charts.py, then the page. The section between the "analysis" markers of the
     existing page is hand-written (from the measured data) and kept as it is.
"""
import argparse
import csv
import datetime
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchmark_charts as charts  # noqa: E402

ANALYSIS_BEGIN = "<!-- analysis (hand-written; kept by perf/make_benchmarks.py) -->"
ANALYSIS_END = "<!-- end of analysis -->"
WEAR_TOLERANCES = [1e-2, 1e-4, 1e-6, 1e-8]
FAMILY_TEXT = {
    "fclib": "fclib files of ../shared/data/fclib (Box_Stacks is a global problem: skipped)",
    "dump-packing": "`delassus run -scene packing -steps 60`, steps 20, 40, 60",
    "dump-wear": "`delassus run -scene wear -steps 40`, steps 10, 20, 30, 40",
    "mass_ratio": "box packing, odd discs' mass × ratio",
    "friction": "box packing, μ of every contact",
    "alert_distance": "box packing, contacts within d·R̄ (redundancy)",
    "duplicated": "box packing, every contact k times (rank-deficient W)",
    "time_step": "box packing, h",
    "cohesive_contact": "box packing pulled apart, cohesive_contact_2d, γ / m̄g",
    "cohesive_zone": "box packing pulled apart, cohesive_zone_2d bonds, C_n = C_t",
    "column": "n discs in a channel one diameter wide (3n contacts on 3n dofs)",
}


def machine():
    cpu = "unknown CPU"
    with open("/proc/cpuinfo") as info:
        for line in info:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    uname = subprocess.run(["uname", "-a"], capture_output=True, text=True).stdout.strip()
    return uname, cpu, os.cpu_count()


def timed(command, log):
    start = time.monotonic()
    print("+", " ".join(command), flush=True)
    with open(log, "a") as out:
        done = subprocess.run(command, stdout=out, stderr=subprocess.STDOUT)
    if done.returncode != 0:
        raise SystemExit(f"failed ({done.returncode}): {' '.join(command)}; see {log}")
    return time.monotonic() - start


def wear_tradeoff(delassus, scratch, log):
    import h5py
    rows = []
    for tolerance in WEAR_TOLERANCES:
        output = os.path.join(scratch, f"wear-tol-{tolerance:.0e}.h5")
        before = os.path.getsize(log) if os.path.exists(log) else 0
        seconds = timed([delassus, "run", "-scene", "wear", "-steps", "100", "-cs_tol",
                         f"{tolerance:g}", "-output", output, "-wear_figures", "0"], log)
        with open(log) as stream:
            stream.seek(before)
            printed = stream.read()
        # "100 steps, 490 solver iterations, max common error …; seconds detect … solve 0.15 …"
        solve = re.search(r"seconds detect \S+ assemble \S+ solve (\S+)", printed)
        # (the scene's settling before bonding prints its own count first; not this one)
        iterations = re.search(r"\d+ steps, (\d+) solver iterations, max common error", printed)
        with h5py.File(output, "r") as run:
            damage = run["/scene/damage"][()]
            friction = run["/scene/friction"][()]
        half = friction[len(friction) // 2:]
        rows.append({"tolerance": tolerance, "wall_seconds": seconds,
                     "solve_seconds": float(solve.group(1)) if solve else math.nan,
                     "iterations": float(iterations.group(1)) if iterations else math.nan,
                     "final_damage": float(damage[-1]),
                     "mean_friction": float(sum(half) / max(1, len(half)))})
    path = os.path.join(scratch, "wear-tradeoff.csv")
    with open(path, "w") as out:
        out.write("tolerance,wall_seconds,solve_seconds,iterations,final_damage,mean_friction\n")
        for r in rows:
            out.write(f"{r['tolerance']:g},{r['wall_seconds']:.3f},{r['solve_seconds']:.3f},"
                      f"{r['iterations']:.0f},{r['final_damage']:.6g},{r['mean_friction']:.6g}\n")
    return path, rows


def run_measurements(args, delassus, driver, scratch, dumps, log, steps):
    """Steps 1-3 of the docstring: dumps, the driver, the wear trade-off (each timed)."""
    start = time.monotonic()
    steps["dumps"] = timed([delassus, "run", "-scene", "packing", "-steps", "60", "-cs_dump_steps",
                            "20:60:20", "-cs_dump_prefix", os.path.join(dumps, "packing")], log)
    steps["dumps"] += timed([delassus, "run", "-scene", "wear", "-steps", "40", "-cs_dump_steps",
                             "10:40:10", "-cs_dump_prefix", os.path.join(dumps, "wear"),
                             "-wear_figures", "0"], log)
    driver_command = [driver, "-bench_fclib", "../shared/data/fclib", "-bench_dumps", dumps,
                      "-bench_families", "all", "-bench_tol", "1e-8", "-bench_max_time",
                      args.max_time, "-bench_summary", os.path.join(scratch, "bench-summary.csv"),
                      "-bench_history", os.path.join(scratch, "bench-history.csv")]
    steps["driver"] = timed(driver_command, log)
    _, wear_rows = wear_tradeoff(delassus, scratch, log)
    steps["wear"] = sum(r["wall_seconds"] for r in wear_rows)
    steps["measurements"] = time.monotonic() - start


def write_steps(scratch, steps):
    with open(os.path.join(scratch, "steps.json"), "w") as out:
        json.dump(steps, out)


def read_steps(scratch):
    with open(os.path.join(scratch, "steps.json")) as stream:
        return json.load(stream)


def read_wear(path):
    with open(path, newline="") as stream:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(stream)]


def kept_analysis(path):
    if not os.path.exists(path):
        return None
    text = open(path).read()
    if ANALYSIS_BEGIN in text and ANALYSIS_END in text:
        return text[text.index(ANALYSIS_BEGIN):text.index(ANALYSIS_END) + len(ANALYSIS_END)]
    return None


def fmt_time(seconds):
    if not math.isfinite(seconds):
        return "–"
    return f"{seconds:.2g}"


def family_rows(rows):
    by_family = defaultdict(list)
    for r in rows:
        if r["repeat"] == 0:
            by_family[r["family"]].append(r)
    return by_family


def problem_set_table(rows):
    lines = ["| family | what | points | contacts | unknowns per dof |", "|---|---|---|---|---|"]
    for family, members in family_rows(rows).items():
        problems = {}
        for r in members:
            problems[r["problem"]] = r
        contacts = sorted(r["contacts"] for r in problems.values())
        ratios = sorted(r["unknowns"] / r["dofs"] for r in problems.values() if r["dofs"] > 0)
        ratio = f"{ratios[0]:.2f}–{ratios[-1]:.2f}" if ratios else "–"
        lines.append(f"| {family} | {FAMILY_TEXT.get(family, '')} | {len(problems)} |"
                     f" {contacts[0]}–{contacts[-1]} | {ratio} |")
    return lines


def best_table(rows, history):
    lines = ["| family | problems | best at 1e-4: solved, median s | best at 1e-8: solved, median s |"
             " runner-up at 1e-8 |", "|---|---|---|---|---|"]
    for family, members in family_rows(rows).items():
        problems = sorted({r["problem"] for r in members})
        ranking = {}
        for tolerance in (1e-4, 1e-8):
            scores = []
            for name in charts.option_sets(members):
                mine = [r for r in members if r["option_set"] == name]
                times = [charts.time_to_reach(r, history, tolerance) for r in mine]
                reached = [t for t in times if math.isfinite(t)]
                # Most problems solved first, then the smallest median time over those solved.
                scores.append((-len(reached), charts.median(reached) if reached else math.inf,
                               name))
            scores.sort()
            ranking[tolerance] = scores
        def cell(score):
            return f"**{score[2]}** {-score[0]}/{len(problems)}, {fmt_time(score[1])}"
        b4, b8 = ranking[1e-4][0], ranking[1e-8][0]
        second = ranking[1e-8][1] if len(ranking[1e-8]) > 1 else None
        lines.append(f"| {family} | {len(problems)} | {cell(b4)} | {cell(b8)} |"
                     f" {cell(second) if second else '–'} |")
    return lines


def failure_table(rows):
    """Per option set and family: converged / failed / refused counts and the typical failure."""
    sets = charts.option_sets(rows)
    fams = list(family_rows(rows))
    lines = ["| option set | " + " | ".join(fams) + " |", "|---|" + "---|" * len(fams)]
    for name in sets:
        cells = []
        for family in fams:
            mine = [r for r in rows if r["family"] == family and r["option_set"] == name
                    and r["repeat"] == 0]
            ok = sum(r["reason"] == charts.CONVERGED for r in mine)
            refused = sum(r["reason"] == "refused" for r in mine)
            cells.append(f"{ok}/{len(mine)}" + (f" ({refused} ref.)" if refused else ""))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def failure_reasons(rows):
    """The distinct (option set, reason, message head) of the failures, with their problems."""
    groups = defaultdict(list)
    for r in rows:
        if r["repeat"] != 0 or r["reason"] == charts.CONVERGED:
            continue
        message = r["message"]
        for marker in (" at iteration", " after ", " (contact", ", framework error"):
            if marker in message:
                message = message[:message.index(marker)]
        # Sizes, indices and μ vary from problem to problem; the cause does not.
        message = re.sub(r"(?<![\w.])\d+(\.\d+)?(?![\w.])", "N", message)
        groups[(r["option_set"], r["reason"], message[:160])].append(r)
    lines = ["| option set | reason | message (head) | where (problem: final error) |",
             "|---|---|---|---|"]
    for (name, reason, message), members in sorted(groups.items()):
        where = ", ".join(
            f"{r['problem']}" + (f": {r['error']:.1e}" if math.isfinite(r["error"]) and
                                 r["reason"] != "refused" else "")
            for r in members[:6])
        if len(members) > 6:
            where += f", … ({len(members)} in all)"
        lines.append(f"| {name} | {reason} | {message.replace('|', '/')} | {where} |")
    return lines


def file_table(rows):
    """Every option set on every file problem: seconds if converged, else the reason."""
    files = [r for r in rows if not r["family"] in charts.GENERATED and r["repeat"] == 0]
    sets = charts.option_sets(rows)
    problems = []
    for r in files:
        if r["problem"] not in problems:
            problems.append(r["problem"])
    short = {"DIVERGED_MAX_TIME": "time", "DIVERGED_MAX_IT": "max it", "DIVERGED_BREAKDOWN": "brk",
             "DIVERGED_NAN": "NaN", "DIVERGED_LOCAL_SOLVE": "local", "refused": "ref.",
             "DIVERGED_FALSE_SUCCESS": "false"}
    lines = ["| problem | " + " | ".join(sets) + " |", "|---|" + "---|" * len(sets)]
    for problem in problems:
        cells = []
        for name in sets:
            r = next((x for x in files if x["problem"] == problem and x["option_set"] == name), None)
            if r is None:
                cells.append("")
            elif r["reason"] == charts.CONVERGED:
                cells.append(f"{r['seconds']:.2g}")
            else:
                err = f" {r['error']:.0e}" if math.isfinite(r["error"]) else ""
                cells.append(short.get(r["reason"], r["reason"]) + err)
        lines.append(f"| {problem} | " + " | ".join(cells) + " |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--scratch", default=None, help="work folder (default: a new temp dir)")
    parser.add_argument("--max-time", default="1", help="seconds per solve (default 1)")
    parser.add_argument("--out", default="docs/benchmarks.md")
    parser.add_argument("--figures", default="docs/figures")
    parser.add_argument("--reuse", action="store_true",
                        help="reuse the CSV files of --scratch (no dumps, driver or wear runs)")
    args = parser.parse_args()
    if args.reuse and not args.scratch:
        raise SystemExit("--reuse needs --scratch, the folder of an earlier run")
    delassus = os.path.join(args.build, "delassus")
    driver = os.path.join(args.build, "perf", "delassus_benchmark")
    for program in (delassus, driver):
        if not os.access(program, os.X_OK):
            raise SystemExit(f"{program} not found: build it first (cmake --build {args.build} "
                             "--target delassus delassus_benchmark)")
    scratch = args.scratch or tempfile.mkdtemp(prefix="delassus-bench-")
    dumps = os.path.join(scratch, "dumps")
    os.makedirs(dumps, exist_ok=True)
    log = os.path.join(scratch, "make_benchmarks.log")
    steps = {}

    summary_csv = os.path.join(scratch, "bench-summary.csv")
    history_csv = os.path.join(scratch, "bench-history.csv")
    if args.reuse:
        steps.update(read_steps(scratch))
        wear_csv = os.path.join(scratch, "wear-tradeoff.csv")
        wear_rows = read_wear(wear_csv)
    else:
        run_measurements(args, delassus, driver, scratch, dumps, log, steps)
        write_steps(scratch, steps)
        wear_csv = os.path.join(scratch, "wear-tradeoff.csv")
        wear_rows = read_wear(wear_csv)
    steps.pop("peer", None)
    steps.pop("storage", None)

    # The peer's page (perf/peer_table.py, another helper's): run when it and its table
    # program exist; a failure there is reported on this page, it does not stop it.
    peer_script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "peer_table.py")
    peer_table = os.path.join(args.build, "perf", "delassus_peer_table")
    peer_note = None
    if not os.path.exists(peer_script):
        peer_note = "perf/peer_table.py did not exist when this page was generated"
    elif not os.access(peer_table, os.X_OK):
        peer_note = (f"{peer_table} was not built (cmake --build {args.build} --target "
                     "delassus_peer_table), so perf/peer_table.py was not run")
    else:
        try:
            steps["peer"] = timed([sys.executable, peer_script, "--table", peer_table], log)
        except SystemExit as failure:
            peer_note = f"perf/peer_table.py failed: {failure}"
    peer_done = peer_note is None

    # NSGS's storage modes (explicit W, velocity form, matrix-free W): their own page too.
    storage_script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "storage_table.py")
    storage_program = os.path.join(args.build, "perf", "delassus_storage_benchmark")
    storage_note = None
    if not os.access(storage_program, os.X_OK):
        storage_note = (f"{storage_program} was not built (cmake --build {args.build} --target "
                        "delassus_storage_benchmark)")
    else:
        try:
            steps["storage"] = timed([sys.executable, storage_script, "--program",
                                      storage_program], log)
        except SystemExit as failure:
            storage_note = f"perf/storage_table.py failed: {failure}"

    chart_start = time.monotonic()
    rows = charts.load_summary(summary_csv)
    history = charts.load_history(history_csv)
    os.makedirs(args.figures, exist_ok=True)
    figures = [charts.work_precision(rows, history, args.figures),
               charts.histories(rows, history, args.figures),
               charts.performance_profile(rows, history, 1e-4, args.figures),
               charts.performance_profile(rows, history, 1e-8, args.figures),
               charts.failure_map(rows, args.figures),
               charts.wear_tradeoff(wear_csv, args.figures)]
    steps["charts"] = time.monotonic() - chart_start
    # The page's time is that of the measurements plus this invocation's own steps.
    total = (steps.get("measurements", 0.0) + steps.get("peer", 0.0) + steps.get("storage", 0.0)
             + steps["charts"])

    uname, cpu, cores = machine()
    rel = {os.path.basename(f): os.path.relpath(f, os.path.dirname(args.out)) for f in figures}
    solves = len(rows)
    converged = sum(r["reason"] == charts.CONVERGED for r in rows)
    false_claims = sum(r["reason"] == "DIVERGED_FALSE_SUCCESS" for r in rows)
    lines = [
        "# Solver benchmarks: speed against accuracy, failure maps",
        "",
        "Regenerate everything on this page (charts, tables, machine, date) with one command,",
        "from the repository root, after building `delassus` and `delassus_benchmark`:",
        "",
        "```",
        "cmake --build build --target delassus delassus_benchmark",
        "perf/make_benchmarks.py --build build     # [--max-time 1] [--scratch DIR]",
        "perf/make_benchmarks.py --scratch DIR --reuse   # page and charts again from DIR's CSVs",
        "```",
        "",
        f"Generated on {datetime.date.today().isoformat()} in {total:.0f} s "
        f"(dumps {steps['dumps']:.0f} s, driver {steps['driver']:.0f} s, wear trade-off "
        f"{steps['wear']:.0f} s" + (f", peer {steps['peer']:.0f} s" if peer_done else "") +
        (f", storage modes {steps['storage']:.0f} s" if "storage" in steps else "") +
        f", charts {steps['charts']:.0f} s).",
        f"Machine: `{uname}`; CPU {cpu}, {cores} cores (shared with other jobs: times are wall "
        "seconds and carry that noise).",
        "",
        "Every solve: one `ContactSolver` from r = 0, tolerance 1e-8 on the framework's common "
        f"error, at most 100 000 iterations and {args.max_time} s (`ContactSolver::set_max_time`);"
        " the error history is recorded through `ContactSolver::set_monitor_callback`. The time "
        "to reach a looser tolerance (1e-4 in the profiles) is read from that history. Only the "
        "framework's verdict counts: `CONVERGED_ERROR_TOL` means error ≤ 1e-8. "
        f"{solves} solves, {converged} converged, {false_claims} false claims of success.",
        "The driver: `build/perf/delassus_benchmark -help` (perf/benchmark.cpp); the raw CSV files"
        " are left in the scratch folder, not in the repository.",
        "",
        "## Problem sets",
        "",
        *problem_set_table(rows),
        "",
        "Option sets (`delassus_benchmark -bench_list`): " + ", ".join(
            f"`{name}`" for name in charts.option_sets(rows)) +
        " — `nsgs_reverse` sweeps contacts in reverse order (packings number them bottom up),"
        " `nsn_fb` is Newton on Fischer–Burmeister, `tao_lcp` Tao on the exact LCP form (Tao's"
        " default box form takes Signorini–Coulomb only); lemke with `-cs_lemke_max_size 4000`, enum"
        " with its size guard of 20 unknowns (larger LCPs are reported as refused).",
        "",
        "## Which strategy is best for which family",
        "",
        "Ranked by problems solved, then by the median time over those solved; times in seconds.",
        "",
        *best_table(rows, history),
        "",
        "## Work–precision and convergence histories",
        "",
        f"![work-precision]({rel['bench-work-precision.png']})",
        "",
        f"![histories]({rel['bench-histories.png']})",
        "",
        "## Performance profiles (Dolan–Moré)",
        "",
        "For each problem the best time among option sets to reach the tolerance; ρ(τ) is the "
        "fraction of problems an option set solves within τ × that best time (problems nobody "
        "solves are left out).",
        "",
        f"![profile 1e-4]({rel['bench-profile-1e-4.png']})",
        "",
        f"![profile 1e-8]({rel['bench-profile-1e-8.png']})",
        "",
        "## Failure map",
        "",
        f"![failure map]({rel['bench-failure-map.png']})",
        "",
        "Converged / solves per option set and family (ref. = refused):",
        "",
        *failure_table(rows),
        "",
        "Why they fail — every distinct (option set, reason, message) of a solve that did not "
        "converge:",
        "",
        *failure_reasons(rows),
        "",
        "## Files: fclib and dumped problems",
        "",
        "Seconds to 1e-8 where converged; else why it stopped and the final error "
        "(time = budget spent, brk = breakdown, ref. = refused).",
        "",
        *file_table(rows),
        "",
        "## Simulation-level trade-off: the wear case against the solver tolerance",
        "",
        "`delassus run -scene wear -steps 100 -cs_tol T` (the wear case's own solver, nsn with prox as fallback): final damage "
        "1 − β (/scene/damage) and mean friction over the second half (/scene/friction), "
        "against the time the 100 steps' solves took (the run's own `seconds … solve`). The "
        "run's wall time is in the table too: it also holds the scene's settling before "
        "bonding, which does not depend on -cs_tol.",
        "",
        "| tolerance | wall s | of which solve s | solver iterations | final damage |"
        " mean friction |",
        "|---|---|---|---|---|---|",
        *[f"| {r['tolerance']:g} | {r['wall_seconds']:.1f} | {r['solve_seconds']:.2f} |"
          f" {r['iterations']:.0f} | {r['final_damage']:.4f} | {r['mean_friction']:.4f} |"
          for r in wear_rows],
        "",
        f"![wear trade-off]({rel['bench-wear-tradeoff.png']})",
        "",
        "## Ours against Siconos",
        "",
        ("Side by side with Siconos numerics 4.4: [benchmarks-peer.md](benchmarks-peer.md) "
         "(perf/peer_table.py, regenerated by the same command)." if peer_done else
         "**Placeholder:** ours against Siconos numerics 4.4 is the page "
         "[benchmarks-peer.md](benchmarks-peer.md), written by perf/peer_table.py; "
         f"{peer_note}. Once it runs, perf/make_benchmarks.py regenerates it and links it here."),
        "",
        "## NSGS storage modes: explicit W against H and M⁻¹",
        "",
        ("Sweeps over the explicit W, over H and M⁻¹ (velocity form), and on a matrix-free W: "
         "[benchmarks-storage.md](benchmarks-storage.md) (perf/storage_table.py, regenerated by "
         "the same command)." if storage_note is None else
         f"**Not regenerated:** [benchmarks-storage.md](benchmarks-storage.md); {storage_note}."),
        "",
    ]
    analysis = kept_analysis(args.out) or "\n".join([
        ANALYSIS_BEGIN, "## Reading the data", "", "(to be written from the measured data)",
        ANALYSIS_END])
    lines += [analysis, ""]
    with open(args.out, "w") as out:
        out.write("\n".join(lines))
    print(f"wrote {args.out} and {len(figures)} figures in {total:.0f} s; scratch {scratch}")


if __name__ == "__main__":
    main()
