"""`sparsebody replay --out-json / --out-csv` on a demo log, checked as a user's test would:
every JSON line validates against docs/schema/ticks-v1.schema.json (python3-jsonschema), the
ticks are consecutive at the model's rate, the CSV holds the same numbers as the JSON, the
BVH has as many frames, and the body sits where the devices are.

    replay_output_test.py SPARSEBODY_CLI SOURCE_DIR
"""
import csv
import json
import math
import pathlib
import subprocess
import sys
import tempfile

import jsonschema

cli, source = sys.argv[1], pathlib.Path(sys.argv[2])
schema = json.loads((source / "docs" / "schema" / "ticks-v1.schema.json").read_text())
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    subprocess.run([cli, "demo", "--out-dir", str(tmp), "--seconds", "8"], check=True,
                   stdout=subprocess.DEVNULL)
    log = tmp / "walk_and_reach_devices.csv"
    out = subprocess.run([cli, "replay", "--log", str(log), "--out-json", str(tmp / "t.jsonl"),
                          "--out-csv", str(tmp / "t.csv"), "--out-bvh", str(tmp / "t.bvh")],
                         check=True, capture_output=True, text=True).stdout
    lines = (tmp / "t.jsonl").read_text().splitlines()
    ticks = [json.loads(line) for line in lines]
    rows = list(csv.DictReader(open(tmp / "t.csv")))
    bvh_frames = int(next(l for l in open(tmp / "t.bvh") if l.startswith("Frames:")).split()[1])

    check(len(ticks) > 200, f"only {len(ticks)} ticks")
    check(f": {len(ticks)} ticks at 30 Hz" in out, f"the summary does not count {len(ticks)}: {out}")
    for i, t in enumerate(ticks):
        errors = [e.message for e in validator.iter_errors(t)]
        check(not errors, f"line {i + 1}: {errors[:3]}")
        check(t["tick"] == i and t["stream"] == 1 and t["valid"], f"line {i + 1}: tick/stream/valid")
        if i > 0:
            step = t["t_ns"] - ticks[i - 1]["t_ns"]
            check(abs(step - 1e9 / 30) <= 1, f"line {i + 1}: {step} ns after the previous tick")
        head, headset = t["joints"]["head"]["position"], t["devices"]["head"]["position"]
        check(math.dist(head, headset) < 0.2, f"line {i + 1}: head joint {math.dist(head, headset):.3f} m from the headset")
        feet = min(t["joints"]["left_foot"]["position"][1], t["joints"]["right_foot"]["position"][1])
        check(-0.1 < feet < 0.3, f"line {i + 1}: the lower foot at {feet:.3f} m")
        for name, joint in t["joints"].items():
            n = math.sqrt(sum(c * c for c in joint["rotation"]))
            check(abs(n - 1) < 1e-9, f"line {i + 1}: {name}'s rotation has norm {n}")

    check(len(rows) == len(ticks), f"{len(rows)} CSV rows, {len(ticks)} JSON lines")
    check(bvh_frames == len(ticks), f"{bvh_frames} BVH frames, {len(ticks)} JSON lines")
    for i, (row, t) in enumerate(zip(rows, ticks)):
        check(int(row["t_ns"]) == t["t_ns"] and int(row["valid"]) == 1, f"CSV row {i + 1}: time or validity")
        for name, joint in t["joints"].items():
            values = [float(row[f"{name}_{c}"]) for c in ("px", "py", "pz", "qw", "qx", "qy", "qz")]
            check(values == joint["position"] + joint["rotation"], f"CSV row {i + 1}: {name} differs from JSON")
        check(float(row["device_head_py"]) == t["devices"]["head"]["position"][1]
              and row["device_left_hand_state"] == t["devices"]["left_hand"]["state"],
              f"CSV row {i + 1}: devices differ from JSON")

    # The schema check can fail: a line with a joint missing, or a position cut short.
    broken = json.loads(lines[0])
    del broken["joints"]["left_wrist"]
    broken["devices"]["head"]["position"] = [0.0, 1.6]
    check(len(list(validator.iter_errors(broken))) >= 2, "the schema accepts a broken line")

for f in failures[:20]:
    print("FAIL:", f)
if failures:
    sys.exit(f"{len(failures)} failures")
print(f"replay output: {len(ticks)} ticks valid against the schema; CSV and BVH agree")
