#!/usr/bin/python3
"""Figures of a wear run (`delassus run -scene wear -output RUN.h5`): the global damage and the
damage per pair of phases against time, the friction coefficient mu(t) at the friction surface and
the third-body count, and the final sample coloured by the particles' adhesion beta_i (the
paper's Fig. 10). Writes PREFIX-damage.png and PREFIX-particles.png.

    tools/plot_wear.py RUN.h5 PREFIX
"""

import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
import numpy as np  # noqa: E402

from wear_run_file import read_scene, run_text, wear_phases  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description="Figures of a wear run's HDF5 file.")
    parser.add_argument("run", help="the run file (delassus run -scene wear -output RUN.h5)")
    parser.add_argument("prefix", help="writes PREFIX-damage.png and PREFIX-particles.png")
    arguments = parser.parse_args()
    path, prefix = arguments.run, arguments.prefix
    try:
        run_file = h5py.File(path, "r")
    except OSError as error:
        parser.error(f"cannot read the run file '{path}': {error}")
    with run_file as f:
        scene = read_scene(f)
        # Up to four snapshots carrying β_i (contactor_adhesion), evenly spread, the last
        # included (the paper's Fig. 10); else the last snapshot with the final β_i.
        names = sorted(f["snapshots"])
        with_field = [n for n in names if "contactor_adhesion" in f["snapshots"][n]]
        chosen = [with_field[round(k * (len(with_field) - 1) / 3)] for k in range(4)] \
            if len(with_field) >= 4 else with_field or names[-1:]
        snapshots = []
        for name in dict.fromkeys(chosen):
            group = f["snapshots"][name]
            snapshots.append(({key: group[key][:] for key in group}, float(group.attrs["time"])))
        command = run_text(f, "command")
        phase = wear_phases(f)
    time = scene["time"]

    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7.5), sharex=True)
    top.plot(time, scene["damage"], "k-", lw=2, label="global 1 − β (eq. 8)")
    top.plot(time, scene["damage_matrix"], label="matrix–matrix")
    top.plot(time, scene["damage_interface"], label="matrix–inclusion")
    top.plot(time, scene["damage_inclusion"], label="inclusion–inclusion")
    top.set_ylabel("damage 1 − β")
    top.legend(loc="upper left")
    twin = top.twinx()
    if "third_body_thickness" in scene:
        twin.plot(time, scene["third_body_thickness"], "C7:", label="third-body layer")
        twin.set_ylabel("third-body layer, equivalent thickness (µm)", color="C7")
    else:
        twin.plot(time, scene["third_body"], "C7:", label="third-body discs")
        twin.set_ylabel("third-body discs", color="C7")
    bottom.plot(time, scene["friction"], "C3-", lw=1, label="μ = |R_x| / |R_y| (eq. 9)")
    for key, style, label in [("first_body_qp", "C0-", "q/p first body (eq. 10)"),
                              ("third_body_qp", "C2-", "q/p third body"),
                              ("interface_qp", "C1:", "q/p first/third-body interface")]:
        if key in scene:
            bottom.plot(time, scene[key], style, lw=0.8, alpha=0.8, label=label)
    # q/p of a set that carries almost no pressure (a first third-body disc) is huge and
    # meaningless, and so is μ in the first steps, while the friction surface carries almost no
    # normal force (2.6-9.6 for two steps at 40 x 20 µm): the axis is kept to the range of μ
    # without its top 0.5 %.
    steady_top = float(np.nanpercentile(scene["friction"], 99.5))
    bottom.set_ylim(0.0, max(1.0, 1.2 * steady_top))
    bottom.set_ylabel("friction μ, q/p")
    bottom.legend(loc="upper right", fontsize=8)
    bottom.set_xlabel("time (µs)")
    figure.suptitle("wear run: " + command[:110], fontsize=8)
    figure.tight_layout()
    figure.savefig(prefix + "-damage.png", dpi=110)

    # One panel per snapshot, stacked, each as tall as the sample's aspect asks (a 20 x 10 µm
    # sample with its first bodies: 3.6 in of an 8 in wide figure), plus its title line.
    # Positions are unwrapped (periodic x): each panel wraps them into one period, that of the
    # upper body's row of touching discs, 2 r per disc (the same discs in every snapshot).
    last = snapshots[-1][0]
    lowest = (last["contactor_centres"][:, 1] - last["contactor_radii"]).min()
    highest = (last["contactor_centres"][:, 1] + last["contactor_radii"]).max()
    upper_discs = np.flatnonzero(last["contactor_phases"] == phase["upper_body"])
    period = 2.0 * last["contactor_radii"][upper_discs].sum() if len(upper_discs) else None
    width = period if period else np.ptp(last["contactor_centres"][:, 0])
    panel = 6.4 * (highest - lowest) / width
    figure, axes = plt.subplots(len(snapshots), 1, sharex=True, squeeze=False,
                                figsize=(8, len(snapshots) * (panel + 0.45) + 0.9),
                                layout="constrained")
    figure.suptitle("adhesion β_i of each particle (eq. 7; white dots: inclusions; grey: first "
                    "bodies)", fontsize=10)
    for axis, (snapshot, when) in zip(axes[:, 0], snapshots):
        centres = snapshot["contactor_centres"].copy()
        radii = snapshot["contactor_radii"]
        phases = snapshot["contactor_phases"]
        sample = np.flatnonzero(np.isin(phases, [phase["matrix"], phase["inclusion"]]))
        if "contactor_adhesion" in snapshot:
            values = snapshot["contactor_adhesion"][sample]
        else:
            adhesion = scene["particle_adhesion"]
            values = adhesion[sample] if len(adhesion) == len(sample) else np.ones(len(sample))
        if period:
            centres[:, 0] = np.mod(centres[:, 0], period)
        discs = [Circle(centres[c], radii[c]) for c in sample]
        collection = PatchCollection(discs, cmap="viridis", edgecolor="none")
        collection.set_array(values)
        collection.set_clim(0.0, 1.0)
        axis.add_collection(collection)
        inclusions = [Circle(centres[c], 0.35 * radii[c])
                      for c in np.flatnonzero(phases == phase["inclusion"])]
        axis.add_collection(PatchCollection(inclusions, facecolor="white", edgecolor="none",
                                            alpha=0.6))
        bodies = [Circle(centres[c], radii[c]) for c in np.flatnonzero(
            np.isin(phases, [phase["upper_body"], phase["lower_body"]]))]
        axis.add_collection(PatchCollection(bodies, facecolor="0.6", edgecolor="none"))
        axis.set_aspect("equal")
        axis.autoscale_view()
        axis.set_ylabel("y (µm)")
        axis.set_title(f"t = {when:.4g} µs", fontsize=9)
    axes[-1, 0].set_xlabel("x (µm)")
    figure.colorbar(collection, ax=axes[:, 0].tolist(), label="β_i (eq. 7)",
                    shrink=min(1.0, 0.5 + 0.5 / len(snapshots)))
    figure.savefig(prefix + "-particles.png", dpi=110)
    print(f"wrote {prefix}-damage.png and {prefix}-particles.png")


if __name__ == "__main__":
    main()
