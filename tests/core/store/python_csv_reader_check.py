"""Checks read_export() from docs/researcher-guide.md against the database (issue #19).

Usage: python3 python_csv_reader_check.py READ_EXPORT.py READ_CHANNEL.py DB SESSION_ID SAMPLES.csv
Runs both snippets exactly as the docs give them: read_export() on the CSV export, and, as the
reference, read_channel() from docs/storage.md (which python_reader_check.py holds to the
export). Every channel must come back with its unit from session_channel and its samples: doubles
bit for bit (NaN as NaN), integers as their nearest double, t [s] as loop_time / 1e9 rounded once.
Prints "OK <channels> <rows>".
"""
import sqlite3
import sys
from decimal import Decimal, getcontext

import numpy as np


def load(path, name):
    namespace = {}
    exec(compile(open(path).read(), path, "exec"), namespace)
    return namespace[name]


read_export = load(sys.argv[1], "read_export")
read_channel = load(sys.argv[2], "read_channel")
db, session_id, csv_path = sys.argv[3], int(sys.argv[4]), sys.argv[5]

samples, units = read_export(csv_path)
con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
channels = con.execute("SELECT name, unit FROM session_channel WHERE session_id = ? "
                       "ORDER BY channel_index", (session_id,)).fetchall()
con.close()
assert list(samples) == ["t"] + [name for name, _ in channels], list(samples)[:5]
assert units == dict([("t", "s")] + channels), units

getcontext().prec = 40
loop_time = read_channel(db, session_id, "loop_time")
t = np.array([float(Decimal(int(ns)) / Decimal(10**9)) for ns in loop_time])
assert np.array_equal(samples["t"], t), "t [s]"
for name, _ in channels:
    stored, read = read_channel(db, session_id, name), samples[name]
    assert read.dtype == np.float64 and len(read) == len(stored), (name, read.dtype, len(read))
    if stored.dtype.kind == "f":
        nan = np.isnan(stored)
        assert np.array_equal(np.isnan(read), nan), name
        assert np.array_equal(read[~nan].view("<u8"), stored[~nan].view("<u8")), name
    else:
        assert np.array_equal(read, stored.astype(np.float64)), name
print("OK", len(channels), len(t))
