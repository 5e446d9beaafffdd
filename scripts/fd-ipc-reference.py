#!/usr/bin/env python3
"""Measures Fast Downward's `astar(ff())` on an IPC suite on this machine, so that
`courtesy bench-planner` compares against figures taken in the same session rather than the
committed `results.csv` (measured on another day, on a shared machine whose speed varies).

It writes a suite folder: the suite's `instances.csv`, links to its PDDL folders, and a
`results.csv` whose `fd_astar_ff_*` columns (cost, expansions, search seconds, wall seconds of
the whole call, translator included) are measured now, the median of --repeat calls; the other
columns are copied.

    python3 scripts/fd-ipc-reference.py --fast-downward /path/to/downward/fast-downward.py \
        --suite tests/ipc --out /tmp/ipc-now
    target/release/courtesy bench-planner --suite /tmp/ipc-now --repeat 5

Fast Downward is not part of this project: build it from its public source.
"""

import argparse
import csv
import os
import re
import statistics
import sys
import tempfile

from fast_downward import run


def solve(fd, domain, problem, limit):
    """(cost, expansions, search seconds, wall seconds) of one call, or why there are none."""
    with tempfile.TemporaryDirectory() as d:
        code, out, wall = run([sys.executable, fd, domain, problem, "--search", "astar(ff())"],
                              limit, d)
    if code is None:
        return f"no plan within {limit:g} s"
    number = r"([0-9.]+(?:e[-+]?[0-9]+)?)"  # Fast Downward may print 7.2406e-05s
    cost = re.findall(r"Plan cost: (\d+)", out)
    expanded = re.findall(r"Expanded (\d+) state\(s\)\.", out)
    search = re.findall(rf"Search time: {number}s", out)
    if code != 0:
        return f"exit {code}: " + " / ".join(out.strip().splitlines()[-3:])
    if not (cost and expanded and search):
        return "no plan cost, expansions or search time in its output"
    return int(cost[-1]), int(expanded[-1]), float(search[-1]), wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fast-downward", required=True, help="path of fast-downward.py")
    ap.add_argument("--suite", default="tests/ipc")
    ap.add_argument("--out", required=True, help="the suite folder to write")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--time-limit", type=float, default=300)
    args = ap.parse_args()
    suite, fd = os.path.abspath(args.suite), os.path.abspath(args.fast_downward)
    if os.path.realpath(args.out) == os.path.realpath(suite):
        sys.exit("--out must be another folder than --suite: its results.csv would be overwritten")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(suite, "instances.csv")) as f:
        instances = list(csv.DictReader(f))
    with open(os.path.join(suite, "results.csv")) as f:
        reference = list(csv.DictReader(f))
    for name in {i["domain"] for i in instances}:
        link = os.path.join(args.out, name)
        if not os.path.lexists(link):
            os.symlink(os.path.join(suite, name), link)
    with open(os.path.join(suite, "instances.csv")) as src, \
            open(os.path.join(args.out, "instances.csv"), "w") as dst:
        dst.write(src.read())
    by_key = {(r["domain"], r["problem"]): r for r in reference}
    rows, failed = [], 0
    for i, inst in enumerate(instances, 1):
        key = (inst["domain"], inst["problem"])
        folder = os.path.join(suite, inst["domain"])
        runs = [solve(fd, os.path.join(folder, inst["domain_file"]),
                      os.path.join(folder, inst["problem_file"]), args.time_limit)
                for _ in range(args.repeat)]
        row = dict(by_key.get(key, {"domain": key[0], "problem": key[1]}))
        why = next((r for r in runs if isinstance(r, str)), None)
        if why:
            failed += 1
            print(f"{key[0]} {key[1]}: Fast Downward: {why}", file=sys.stderr)
            for col in ("cost", "expansions", "search_s", "wall_s"):
                row[f"fd_astar_ff_{col}"] = ""
        else:
            row["fd_astar_ff_cost"] = runs[0][0]
            row["fd_astar_ff_expansions"] = runs[0][1]
            row["fd_astar_ff_search_s"] = f"{statistics.median(r[2] for r in runs):.4f}"
            row["fd_astar_ff_wall_s"] = f"{statistics.median(r[3] for r in runs):.3f}"
        rows.append(row)
        print(f"  {i}/{len(instances)} {key[0]} {key[1]}", file=sys.stderr, flush=True)
    columns = list(reference[0].keys()) if reference else list(rows[0].keys())
    with open(os.path.join(args.out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {args.out}/results.csv: {len(rows) - failed} of {len(rows)} solved")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
