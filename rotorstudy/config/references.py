"""The validation stage's reference files (``config/reference/*.yaml``), checked before any job.

``validation.reference`` is a published linear model in Padfield's layout,
``validation.flight_test`` flight-test trims against airspeed (both described in their files' comments and in
:mod:`rotorstudy.linear.validation`, which reads them). :func:`reference_file_problems` reads one
with the configuration's reader (:func:`~rotorstudy.config.reader.read_yaml`: duplicate keys and
hostile YAML refused) and lists what is wrong with its layout, in the configuration's message
form, e.g.::

    validation.reference[config/reference/helisim_bo105.yaml].A.20[3]: got [1.0, 2.0]; allowed:
    a list of exactly 8 numbers (row 3 of the state matrix at 20 kt)

The configuration rules call it (so ``rotorstudy validate`` and ``snakemake -n`` refuse a bad
file), and so does the validation stage when it loads the file.
"""
import math

from rotorstudy.config.reader import read_yaml
from rotorstudy.config.schema import format_value, problem
from rotorstudy.errors import ConfigError

__all__ = ["FLIGHT_TEST_QUANTITIES", "PADFIELD_CONTROLS", "PADFIELD_STATES",
           "flight_test_problems", "reference_file_problems", "reference_problems"]

#: Padfield's state order (rows and columns of A) and his control names
PADFIELD_STATES = ("u", "w", "q", "theta", "v", "p", "phi", "r")
PADFIELD_CONTROLS = ("theta_0", "theta_1s", "theta_1c", "theta_0T")
#: the quantities of the flight-test file
FLIGHT_TEST_QUANTITIES = ("theta_0", "theta_1s", "theta_1c", "theta_0T", "pitch_attitude",
                          "power")


def _is_number(value):
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


def _row_problem(where, row, n, what):
    if not (isinstance(row, list) and len(row) == n and all(map(_is_number, row))):
        return problem(where, row, f"a list of exactly {n} finite numbers", what)
    return None


def _matrix_problems(where, matrix, shape, what):
    rows, cols = shape
    if not (isinstance(matrix, list) and len(matrix) == rows):
        return [problem(where, matrix, f"a list of {rows} rows of {cols} numbers", what)]
    found = (_row_problem(f"{where}[{i}]", row, cols, f"row {i} of {what}")
             for i, row in enumerate(matrix))
    return [p for p in found if p]


def _speeds_problems(data, source):
    speeds = data.get("speeds_kt")
    if not (isinstance(speeds, list) and speeds and all(map(_is_number, speeds))):
        return [problem(f"{source}.speeds_kt", speeds, "a non-empty list of finite numbers",
                        "airspeeds of the published matrices [kt]")]
    return []


def reference_problems(data, source):
    """What is wrong with the content of a published linear model (empty: nothing)."""
    if not isinstance(data, dict):
        return [problem(source, data, "a mapping (Padfield's layout: states, equations, "
                                      "controls, speeds_kt, A, B)")]
    problems = []
    for key, expect in (("states", PADFIELD_STATES), ("equations", PADFIELD_STATES),
                        ("controls", PADFIELD_CONTROLS)):
        if data.get(key) != list(expect):
            problems.append(problem(f"{source}.{key}", data.get(key), format_value(list(expect)),
                                    "Padfield's order"))
    problems += _speeds_problems(data, source)
    if problems:
        return problems
    for name, cols, what in (("A", 8, "the state matrix"), ("B", 4, "the control matrix")):
        block = data.get(name)
        if not isinstance(block, dict):
            problems.append(problem(f"{source}.{name}", block, "a mapping from each speed of "
                                                               "speeds_kt to a matrix"))
            continue
        for speed in data["speeds_kt"]:
            if speed not in block:
                problems.append(f"{source}.{name}.{speed}: missing; required, {what} at each "
                                "speed of speeds_kt")
                continue
            problems += _matrix_problems(f"{source}.{name}.{speed}", block[speed], (8, cols),
                                         f"{what} at {speed} kt")
    return problems


def flight_test_problems(data, source):
    """What is wrong with the content of a flight-test file (empty: nothing)."""
    if not isinstance(data, dict):
        return [problem(source, data, "a mapping of " + ", ".join(FLIGHT_TEST_QUANTITIES))]
    problems = []
    for name in FLIGHT_TEST_QUANTITIES:
        entry, where = data.get(name), f"{source}.{name}"
        if not (isinstance(entry, dict) and isinstance(entry.get("unit"), str)
                and isinstance(entry.get("points"), list) and entry["points"]):
            problems.append(problem(where, entry, "a mapping with unit (a string) and points "
                                                  "(a non-empty list of [airspeed kt, value])"))
            continue
        problems += [p for i, pt in enumerate(entry["points"])
                     if (p := _row_problem(f"{where}.points[{i}]", pt, 2,
                                           "[airspeed kt, value]"))]
    return problems


_CHECKS = {"reference": ("reference linear model file", reference_problems),
           "flight_test": ("flight-test file", flight_test_problems)}


def reference_file_problems(path, key, label):
    """Read the file of ``validation.KEY`` (``reference`` or ``flight_test``) and list its
    problems, each starting with ``label``; the file's content is returned too (None when it
    could not be read)."""
    what, check = _CHECKS[key]
    try:
        data = read_yaml(path, what, label=label)
    except ConfigError as exc:
        return None, [str(exc)]
    return data, check(data, label)
