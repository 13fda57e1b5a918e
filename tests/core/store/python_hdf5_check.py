"""Checks the HDF5 export with h5py against the CSV export of the same session (issue #18).

Usage: python3 python_hdf5_check.py READ_HDF5.py SESSION.h5 SAMPLES.csv EVENTS.csv
Runs read_hdf5() from docs/storage.md as printed. Every CSV column must be a channel of the file
with the same unit and the same values: doubles bit for bit (NaN as NaN), integers exactly, t [s]
as loop_time / 1e9 written with nine decimals. Every row of the events file must be an event or a
parameter change of the file, with the same fields. Prints "OK <channels> <rows> <events+changes>".
"""
import csv
import math
import struct
import sys

import numpy as np


def load(path, name):
    namespace = {}
    exec(compile(open(path).read(), path, "exec"), namespace)
    return namespace[name]


def seconds(ns):
    sign = "-" if ns < 0 else ""
    return f"{sign}{abs(ns) // 10**9}.{abs(ns) % 10**9:09d}"


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


read_hdf5 = load(sys.argv[1], "read_hdf5")
channels, units, meta, events, changes = read_hdf5(sys.argv[2])

with open(sys.argv[3], newline="") as f:
    rows = list(csv.reader(line for line in f if not line.startswith("#")))
header, data = rows[0], rows[1:]
names = [cell[: cell.rindex(" [")] for cell in header]
assert names[0] == "t", names[0]
assert sorted(names[1:]) == sorted(channels), (set(names[1:]) ^ set(channels))
loop_time = channels["loop_time"]
assert [r[0] for r in data] == [seconds(int(ns)) for ns in loop_time], "t [s]"
for k, name in enumerate(names[1:], start=1):
    unit = header[k][header[k].rindex(" [") + 2 : -1]
    assert units[name] == unit, (name, units[name], unit)
    values = channels[name]
    assert len(values) == len(data), (name, len(values), len(data))
    column = [r[k] for r in data]
    if values.dtype == np.float64:
        for cell, v in zip(column, values):
            expected = float(cell)
            same = math.isnan(v) if math.isnan(expected) else (
                struct.pack("<d", expected) == struct.pack("<d", float(v)))
            assert same, (name, cell, v)
    else:
        assert values.dtype in (np.int64, np.uint64), (name, values.dtype)
        assert [int(c) for c in column] == [int(v) for v in values], name

with open(sys.argv[4], newline="") as f:
    log = list(csv.DictReader(f))
csv_events = [r for r in log if r["record"] == "event"]
csv_changes = [r for r in log if r["record"] == "parameter"]
assert len(csv_events) == len(events) and len(csv_changes) == len(changes)
for r, e in zip(csv_events, events):
    assert r["t [s]"] == seconds(int(e["t_ns"])), r
    assert r["kind"] == text(e["kind"]) and r["text"] == text(e["text"]), (r, e)
    assert r["code"] == (str(int(e["code"])) if e["has_code"] else ""), (r, e)
    assert r["actor"] == text(e["actor"]) and r["actor_name"] == text(e["actor_name"]), (r, e)
for r, c in zip(csv_changes, changes):
    assert r["t [s]"] == seconds(int(c["t_ns"])) and r["kind"] == text(c["name"]), (r, c)
    assert r["old_value"] == text(c["old_value"]) and r["new_value"] == text(c["new_value"]), r
    assert r["actor_name"] == text(c["actor_name"]), (r, c)
pseudonymized = "therapist" not in meta
assert pseudonymized == ("# therapist:" not in open(sys.argv[3]).read()), "pseudonymisation"
print("OK", len(channels), len(loop_time), len(events) + len(changes))
