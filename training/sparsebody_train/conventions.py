"""The sizes and rates the C++ runtime and the training code share. Their one definition is
core/conventions.hpp; this module reads it, so the two can never disagree."""
import pathlib
import re

HEADER = pathlib.Path(__file__).resolve().parents[2] / "core" / "conventions.hpp"
_LINE = re.compile(r"^inline constexpr (?:std::size_t|double|int) (k\w+) = ([0-9.]+);", re.M)


def _read(path=HEADER):
    try:
        text = path.read_text()
    except OSError as e:
        raise RuntimeError(f"{path}: cannot read the shared conventions ({e}); the training "
                           "package runs from a sparsebody source tree") from e
    values = {name: (float(v) if "." in v else int(v)) for name, v in _LINE.findall(text)}
    wanted = ["kJointCount", "kRot6dValues", "kPoseValues", "kFeatureCount", "kWindowTicks",
              "kModelRateHz"]
    missing = [k for k in wanted if k not in values]
    if missing:
        raise RuntimeError(f"{path}: no line 'inline constexpr ... {missing[0]} = N;'")
    return values


def _read_version(path=HEADER.parents[1] / "VERSION"):
    try:
        return path.read_text().splitlines()[0].strip()
    except (OSError, IndexError) as e:
        raise RuntimeError(f"{path}: cannot read the project's version ({e})") from e


_V = _read()
# The project's version (its one definition, also CMake's): weight files record it.
VERSION = _read_version()
JOINTS = _V["kJointCount"]
ROT6D = _V["kRot6dValues"]
POSE = _V["kPoseValues"]          # root global orientation + 21 local rotations, 6D each
FEATURES = _V["kFeatureCount"]
WINDOW = _V["kWindowTicks"]
RATE_HZ = _V["kModelRateHz"]
assert POSE == JOINTS * ROT6D, f"{HEADER}: kPoseValues is not kJointCount * kRot6dValues"
