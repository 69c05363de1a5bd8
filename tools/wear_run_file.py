"""Reading a wear run file (`delassus run -scene wear -output RUN.h5`): its /run text attributes
and what the numbers of its contactor_phases mean.

delassus writes the phases as the /run attribute phase_names
("matrix,inclusion,upper_body,lower_body", problems/wear/wear_scene.hpp); files written before
that attribute existed (2026-12-15) used the same numbers, which are then assumed.
"""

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
