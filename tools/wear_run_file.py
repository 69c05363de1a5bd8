"""Reading a wear run file (`delassus run -scene wear -output RUN.h5`): its /run text attributes,
what the numbers of its contactor_phases mean, and its /scene time series (read the same way
from the run file of any scene).

delassus writes the phases as the /run attribute phase_names
("matrix,inclusion,upper_body,lower_body", problems/scenes/wear/wear_scene.hpp); files written before
that attribute existed (2026-12-15) used the same numbers, which are then assumed.

A run still going, or stopped, has no run file yet, but its checkpoint holds the output so far
under /output (docs/run.md, "Checkpoint and restart"): open_run reads that in its place.
"""

import contextlib
import os
import sys

import h5py
import numpy as np

FORMER_PHASE_NAMES = "matrix,inclusion,upper_body,lower_body"

# Where the checkpoint of the run writing RUN.h5 is read from when RUN.h5 is not there: the name
# tools/wear_geometry_study.py --checkpoint-every gives it, then the one delassus writes on
# SIGINT / SIGTERM without -checkpoint.
CHECKPOINT_SUFFIXES = (".checkpoint.h5", "-interrupted.checkpoint.h5")

_reported_checkpoints = set()


def checkpoint_names(path):
    """Where the checkpoint of the run writing `path` is looked for, in order."""
    stem = path[:-len(".h5")] if path.endswith(".h5") else path
    return [stem + suffix for suffix in CHECKPOINT_SUFFIXES]


def checkpoint_of(path):
    """The checkpoint standing in for the missing run file `path`, or None."""
    return next((name for name in checkpoint_names(path) if os.path.exists(name)), None)


@contextlib.contextmanager
def open_run(path):
    """The run file `path` open for reading, or when it does not exist, the /output group of its
    checkpoint (checkpoint_of; said once on stderr, with the time it holds). Missing both, the
    error names the files looked for."""
    if os.path.exists(path):
        with h5py.File(path, "r") as f:
            yield f
        return
    checkpoint = checkpoint_of(path)
    if checkpoint is None:
        tried = ", ".join(os.path.basename(name) for name in checkpoint_names(path))
        raise SystemExit(f"{path}: no such run file, nor a checkpoint beside it ({tried})")
    with h5py.File(checkpoint, "r") as f:
        if "checkpoint" not in f or "output" not in f:
            raise SystemExit(f"{checkpoint}: not a delassus checkpoint (no /checkpoint and /output)")
        output = f["output"]
        if checkpoint not in _reported_checkpoints:
            _reported_checkpoints.add(checkpoint)
            end = output["scene"]["time"][-1] if "time" in output["scene"] else float("nan")
            print(f"{path} missing: reading its checkpoint {checkpoint} (up to t = {end:g} us)",
                  file=sys.stderr)
        yield output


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
        raise SystemExit(f"{run_file.file.filename}: /run phase_names '{names}' lacks "
                         f"{', '.join(sorted(missing))}: not a wear run file")
    return phases


def read_scene(run_file, names=None):
    """{name: array} of the /scene time series of an open run file (h5py.File): all of them, or
    only `names`."""
    scene = run_file["scene"]
    return {name: scene[name][:] for name in (scene if names is None else names)}


def scene_series(path, names=None):
    """read_scene of the run file at `path` (or of its checkpoint: open_run)."""
    with open_run(path) as f:
        return read_scene(f, names)


def damage_at(series, when):
    """The global damage of one run's `scene_series` at time `when` (us; a number or an array of
    times), interpolated linearly between the recorded steps."""
    return np.interp(when, series["time"], series["damage"])
