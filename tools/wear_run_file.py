"""Reading a wear run file (`delassus run -scene wear -output RUN.h5`): its /run text attributes,
what the numbers of its contactor_phases mean, and its /scene time series (read the same way
from the run file of any scene).

delassus writes the phases as the /run attribute phase_names
("matrix,inclusion,upper_body,lower_body", problems/wear/wear_scene.hpp); files written before
that attribute existed (2026-12-15) used the same numbers, which are then assumed.
"""

import h5py
import numpy as np

FORMER_PHASE_NAMES = "matrix,inclusion,upper_body,lower_body"


def run_text(run_file, name, default=None):
    """The /run string attribute `name` of an open run file (h5py.File), as str; `default` when
    it is missing (None: it must be there)."""
    attributes = run_file["run"].attrs
    if name not in attributes and default is not None:
        return default
    value = attributes[name]
    return value.decode() if isinstance(value, bytes) else str(value)


def wear_phases(run_file):
    """{name: number} of the phases of an open wear run file (h5py.File)."""
    names = run_text(run_file, "phase_names", FORMER_PHASE_NAMES)
    phases = {name: number for number, name in enumerate(names.split(","))}
    missing = {"matrix", "inclusion", "upper_body", "lower_body"} - set(phases)
    if missing:
        raise SystemExit(f"{run_file.filename}: /run phase_names '{names}' lacks "
                         f"{', '.join(sorted(missing))}: not a wear run file")
    return phases


def read_scene(run_file, names=None):
    """{name: array} of the /scene time series of an open run file (h5py.File): all of them, or
    only `names`."""
    scene = run_file["scene"]
    return {name: scene[name][:] for name in (scene if names is None else names)}


def scene_series(path, names=None):
    """read_scene of the run file at `path`."""
    with h5py.File(path) as f:
        return read_scene(f, names)


def damage_at(series, when):
    """The global damage of one run's `scene_series` at time `when` (us; a number or an array of
    times), interpolated linearly between the recorded steps."""
    return np.interp(when, series["time"], series["damage"])
