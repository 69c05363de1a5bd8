#!/usr/bin/python3
"""Figures and the time-step table of the cohesive zone law (issue 5), from `delassus run -scene
bond` runs: traction against opening for pure opening, pure shear, a mixed path at 30 degrees and
an unloading after partial damage, with the analytic curve of laws/cohesive_zone_law.hpp; and the
errors of peak, peak opening and work as h -> 0.

    tools/wear_law_figures.py build/delassus docs/figures

Writes OUT/bond-curves.png and prints the h table (markdown). Runs in a temporary folder."""

import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from wear_run_file import scene_series  # noqa: E402

STIFFNESS, ENERGY, SPEED, CUTOFF = 1e12, 1.0, 1e-3, 1e-3
CRITICAL = (ENERGY / STIFFNESS) ** 0.5
PEAK = (ENERGY * STIFFNESS) ** 0.5


def run(delassus, folder, name, *options):
    path = os.path.join(folder, name + ".h5")
    command = [delassus, "run", "-scene", "bond", "-output", path, *options]
    printed = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    series = scene_series(path)
    return series, printed


def analytic(separation):
    """Traction magnitude of the rate-independent law on a radial path with Cn = Ct."""
    beta = np.minimum(1.0, ENERGY / (STIFFNESS * separation**2))
    return beta**2 * STIFFNESS * separation


def work(series):
    jump = np.stack([series["opening"], series["shear"]], axis=1)
    traction = np.stack([series["traction_normal"], series["traction_shear"]], axis=1)
    jump = np.vstack([[0.0, 0.0], jump])
    traction = np.vstack([[0.0, 0.0], traction])
    return float(np.sum(0.5 * (traction[1:] + traction[:-1]) * np.diff(jump, axis=0)))


def main():
    delassus, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    with tempfile.TemporaryDirectory() as folder:
        paths = {
            "pure opening": run(delassus, folder, "opening")[0],
            "pure shear": run(delassus, folder, "shear", "-bond_angle", "90")[0],
            "mixed, 30 degrees": run(delassus, folder, "mixed", "-bond_angle", "30")[0],
        }
        unload = run(delassus, folder, "unload", "-bond_unload_at", "2")[0]
        figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
        s = np.linspace(1e-3 * CRITICAL, 8 * CRITICAL, 800)
        left.plot(s / CRITICAL, analytic(s) / PEAK, "k-", lw=3, alpha=0.3, label="analytic")
        for (label, series), style in zip(paths.items(), ["-", "--", ":"]):
            separation = np.hypot(series["opening"], series["shear"])
            traction = np.hypot(series["traction_normal"], series["traction_shear"])
            left.plot(separation / CRITICAL, traction / PEAK, style, label=label)
        left.set_xlim(0, 8)
        left.set_xlabel(r"$|\delta| / \sqrt{w/C}$")
        left.set_ylabel(r"$|$traction$| / \sqrt{w C}$")
        left.set_title("bond opened at constant speed (h V = δc/1000)")
        left.legend()
        right.plot(unload["opening"] / CRITICAL, unload["traction_normal"] / PEAK, label="traction")
        right.plot(unload["opening"] / CRITICAL, unload["adhesion"], label=r"adhesion $\beta$")
        right.plot(s[s < 2 * CRITICAL] / CRITICAL, (0.25**2 * STIFFNESS * s[s < 2 * CRITICAL]) / PEAK,
                   "k:", label=r"$\beta^2 C \delta$, $\beta = 1/4$")
        right.set_xlabel(r"$\delta_n / \sqrt{w/C}$")
        right.set_title("opening to 2 δc, then closing: elastic unloading")
        right.legend()
        figure.tight_layout()
        figure.savefig(os.path.join(out, "bond-curves.png"), dpi=110)

        print("| h (s) | h V / δc | steps | peak error | peak-opening error | work error |")
        print("|---|---|---|---|---|---|")
        expected_work = ENERGY * (1 - 0.5 * CUTOFF)
        for dt in ["1e-5", "3e-6", "1e-6", "3e-7", "1e-7"]:
            series, _ = run(delassus, folder, "h" + dt, "-dt", dt)
            separation = series["opening"]
            top = int(np.argmax(series["traction_normal"]))
            print(f"| {dt} | {float(dt) * SPEED / CRITICAL:.0e} | {len(separation)} | "
                  f"{abs(series['traction_normal'][top] / PEAK - 1):.2e} | "
                  f"{abs(separation[top] / CRITICAL - 1):.2e} | "
                  f"{abs(work(series) / expected_work - 1):.2e} |")


if __name__ == "__main__":
    main()
