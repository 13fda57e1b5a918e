"""Checks the reader from docs/storage.md against a CSV export (issue #5).

Usage: python3 python_reader_check.py SNIPPET.py DB SESSION_ID SAMPLES.csv
Runs the snippet exactly as the docs give it, reads every column of the CSV's header through
read_channel() and compares value by value: doubles bit for bit (NaN as NaN), integers exactly,
t [s] against loop_time / 1e9 in exact decimal arithmetic. Prints "OK <columns> <rows>".
"""
import csv
import sys
from decimal import Decimal

import numpy as np

snippet, db, session_id, csv_path = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
namespace = {}
exec(compile(open(snippet).read(), snippet, "exec"), namespace)
read_channel = namespace["read_channel"]

with open(csv_path, newline="") as f:
    rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
header, data = rows[0], rows[1:]
assert header[0] == "t [s]", header[0]

loop_time = read_channel(db, session_id, "loop_time")
assert loop_time.dtype == np.dtype("<i8"), loop_time.dtype
assert len(loop_time) == len(data), (len(loop_time), len(data))
for row, t in zip(data, loop_time):
    assert Decimal(row[0]) * 10**9 == int(t), (row[0], t)

for column, title in enumerate(header[1:], start=1):
    name, unit = title[:-1].rsplit(" [", 1)
    values = read_channel(db, session_id, name)
    assert len(values) == len(data), (name, len(values), len(data))
    text = [row[column] for row in data]
    if values.dtype.kind == "f":
        parsed = np.array([float(x) for x in text], dtype="<f8")
        nan = np.isnan(values)
        assert np.array_equal(np.isnan(parsed), nan), name
        assert np.array_equal(parsed[~nan].view("<u8"), values[~nan].view("<u8")), name
    else:
        assert all(int(a) == int(b) for a, b in zip(text, values)), name
print("OK", len(header) - 1, len(data))
