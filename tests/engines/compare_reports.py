#!/usr/bin/env python3
"""Compare two `courtesy bench` report directories, ignoring timings.

Usage: python3 tests/engines/compare_reports.py A_DIR B_DIR

Used by tests/engines/slurm.sh to check that merging the shards of a sharded
run (`courtesy bench --merge ... --out MERGED`) gives exactly the report an
unsharded run writes. Both directories must hold the same report files:

  <stem>.json    summary; every value must be equal except timings
  <stem>.csv     summary; every cell must be equal except timing columns
  <world>-<row>.svg    plots; must be byte-identical
  <world>-<row>.jsonl  per-sequence results; every value must be equal
                       except timings (records matched by their `seed`, since
                       a multi-threaded run appends them in completion order)

A timing is a JSON key or CSV column that contains `_ms`, is `wall_s`, or
contains `phases` (the per-step phase breakdown); they differ between any two
runs of the same setting, so they are skipped (the whole subtree, for JSON).

Exit status: 0 if the reports agree, 1 if they differ (each difference is
printed, naming file and field), 2 on a usage error. Standard library only,
so it runs wherever the test runs.
"""

import csv
import json
import math
import os
import sys

REPORT_SUFFIXES = (".json", ".csv", ".svg", ".jsonl")
# Stop listing differences after this many per file: one wrong sum usually
# shows up in every derived number, and the first few say enough.
MAX_DIFFS_PER_FILE = 20


def is_timing_key(key):
    """Whether a JSON key / CSV column holds a timing (differs run to run)."""
    return "_ms" in key or key == "wall_s" or "phases" in key


def fmt(value):
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def same_scalar(a, b):
    # bool is an int subclass in Python: keep true/1 apart, as the JSON does.
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    # Exact equality on purpose: a merge that sums in another order than the
    # unsharded run gives a different last digit, and that is a bug to see.
    return a == b


def diff_json(a, b, path, out):
    """Append to `out` one line per difference between a and b below `path`."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if is_timing_key(key):
                continue
            sub = f"{path}.{key}"
            if key not in b:
                out.append(f"{sub}: only in A ({fmt(a[key])})")
            elif key not in a:
                out.append(f"{sub}: only in B ({fmt(b[key])})")
            else:
                diff_json(a[key], b[key], sub, out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: list length {len(a)} != {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            diff_json(x, y, f"{path}[{i}]", out)
    elif isinstance(a, (dict, list)) or isinstance(b, (dict, list)):
        out.append(f"{path}: {type(a).__name__} != {type(b).__name__}")
    elif not same_scalar(a, b):
        out.append(f"{path}: {fmt(a)} != {fmt(b)}")


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def compare_json(a_path, b_path):
    out = []
    diff_json(load_json(a_path), load_json(b_path), "$", out)
    return out


def read_jsonl(path):
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def compare_jsonl(a_path, b_path):
    a, b = read_jsonl(a_path), read_jsonl(b_path)
    if not a or not b:
        return [f"empty file ({len(a)} vs {len(b)} lines)"]
    out = []
    # The first line describes the setting; the rest are one record a sequence.
    diff_json(a[0], b[0], "line 1 (header) $", out)
    a_recs, b_recs = a[1:], b[1:]
    if len(a_recs) != len(b_recs):
        out.append(f"{len(a_recs)} != {len(b_recs)} sequence records")

    def by_seed(recs, side):
        keyed = {}
        for rec in recs:
            seed = rec.get("seed") if isinstance(rec, dict) else None
            if seed is None:
                return None
            if seed in keyed:
                out.append(f"seed {seed}: recorded twice in {side}")
            keyed[seed] = rec
        return keyed

    a_keyed, b_keyed = by_seed(a_recs, "A"), by_seed(b_recs, "B")
    if a_keyed is None or b_keyed is None:
        # No seeds to match by: fall back to line order.
        for i, (x, y) in enumerate(zip(a_recs, b_recs), start=2):
            diff_json(x, y, f"line {i} $", out)
        return out
    for seed in sorted(set(a_keyed) | set(b_keyed), key=str):
        if seed not in b_keyed:
            out.append(f"seed {seed}: only in A")
        elif seed not in a_keyed:
            out.append(f"seed {seed}: only in B")
        else:
            diff_json(a_keyed[seed], b_keyed[seed], f"seed {seed} $", out)
    return out


def compare_csv(a_path, b_path):
    def rows(path):
        with open(path, newline="", encoding="utf-8") as f:
            return list(csv.reader(f))

    a, b = rows(a_path), rows(b_path)
    if not a or not b:
        return [f"empty file ({len(a)} vs {len(b)} rows)"]
    if a[0] != b[0]:
        return [f"header differs:\n      A: {','.join(a[0])}\n      B: {','.join(b[0])}"]
    header = a[0]
    out = []
    if len(a) != len(b):
        out.append(f"{len(a) - 1} != {len(b) - 1} data rows")
    for line, (ra, rb) in enumerate(zip(a[1:], b[1:]), start=2):
        # Name the row by its leading, non-numeric cells (world,robots,policy).
        label = ",".join(ra[:3])
        if len(ra) != len(rb):
            out.append(f"line {line} ({label}): {len(ra)} != {len(rb)} cells")
            continue
        for col, x, y in zip(header, ra, rb):
            if not is_timing_key(col) and x != y:
                out.append(f"line {line} ({label}) column {col}: {x!r} != {y!r}")
    return out


def compare_bytes(a_path, b_path):
    with open(a_path, "rb") as f:
        a = f.read()
    with open(b_path, "rb") as f:
        b = f.read()
    if a == b:
        return []
    a_lines, b_lines = a.split(b"\n"), b.split(b"\n")
    for i, (x, y) in enumerate(zip(a_lines, b_lines), start=1):
        if x != y:
            return [
                f"not byte-identical ({len(a)} vs {len(b)} bytes); first difference on line {i}:\n"
                f"      A: {x[:160].decode(errors='replace')}\n"
                f"      B: {y[:160].decode(errors='replace')}"
            ]
    return [f"not byte-identical: {len(a_lines)} vs {len(b_lines)} lines ({len(a)} vs {len(b)} bytes)"]


COMPARERS = {".json": compare_json, ".jsonl": compare_jsonl, ".csv": compare_csv, ".svg": compare_bytes}


def report_files(directory):
    return sorted(
        name
        for name in os.listdir(directory)
        if name.endswith(REPORT_SUFFIXES) and os.path.isfile(os.path.join(directory, name))
    )


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    a_dir, b_dir = argv[1], argv[2]
    for d in (a_dir, b_dir):
        if not os.path.isdir(d):
            print(f"compare_reports: not a directory: {d}", file=sys.stderr)
            return 2

    a_files, b_files = report_files(a_dir), report_files(b_dir)
    problems = []  # (file, message)
    for name in sorted(set(a_files) - set(b_files)):
        problems.append((name, f"only in A ({a_dir})"))
    for name in sorted(set(b_files) - set(a_files)):
        problems.append((name, f"only in B ({b_dir})"))
    # Two empty (or half-written) directories must not "agree": insist on a
    # summary and a plot, which every bench run writes.
    for suffix in (".json", ".csv", ".svg"):
        if not any(n.endswith(suffix) for n in a_files):
            problems.append((f"*{suffix}", f"no {suffix} report in A ({a_dir})"))

    common = sorted(set(a_files) & set(b_files))
    for name in common:
        compare = COMPARERS[os.path.splitext(name)[1]]
        try:
            diffs = compare(os.path.join(a_dir, name), os.path.join(b_dir, name))
        except (ValueError, csv.Error, UnicodeDecodeError) as err:
            diffs = [f"cannot parse: {err}"]
        shown = diffs[:MAX_DIFFS_PER_FILE]
        if len(diffs) > len(shown):
            shown.append(f"... and {len(diffs) - len(shown)} more differences")
        problems.extend((name, d) for d in shown)

    if problems:
        print(f"compare_reports: A={a_dir} and B={b_dir} DIFFER:")
        for name, message in problems:
            print(f"  {name}: {message}")
        return 1
    print(f"compare_reports: {len(common)} report files agree (timings ignored): {', '.join(common)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
