"""What the numbers of a wear run file's contactor_phases mean, read from the file.

delassus writes them as the /run attribute phase_names ("matrix,inclusion,upper_body,lower_body",
problems/wear/wear_scene.hpp); files written before that attribute existed (2026-12-15) used the
same numbers, which are then assumed.
"""

FORMER_PHASE_NAMES = "matrix,inclusion,upper_body,lower_body"


def wear_phases(run_file):
    """{name: number} of the phases of an open wear run file (h5py.File)."""
    names = run_file["run"].attrs.get("phase_names", FORMER_PHASE_NAMES)
    if isinstance(names, bytes):
        names = names.decode()
    phases = {name: number for number, name in enumerate(names.split(","))}
    missing = {"matrix", "inclusion", "upper_body", "lower_body"} - set(phases)
    if missing:
        raise SystemExit(f"{run_file.filename}: /run phase_names '{names}' lacks "
                         f"{', '.join(sorted(missing))}: not a wear run file")
    return phases
