#!/usr/bin/env python3
"""Checks that another planner reads Courtesy's exported tasks: every task of every robot of
both worlds, on N seeds, exported with `courtesy world --export`, translated by Fast Downward
(within --translate-limit seconds) and searched by it with `--alias lama-first` (within
--search-limit), each plan checked by `courtesy validate` at the cost Fast Downward reports.

Fast Downward is not part of this project: build it from its public source and name its
`fast-downward.py` (see domains/README.md, "Checked with Fast Downward").

    python3 scripts/fd-check-exports.py --courtesy target/release/courtesy \
        --fast-downward /path/to/downward/fast-downward.py --seeds 20

It prints one line per problem that fails and a summary per world, and with --json writes
every problem's figures.
"""

import argparse
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

from fast_downward import run, stop_running

# The search Fast Downward's users reach for first.
SEARCH = ["--alias", "lama-first"]


def tasks_of(courtesy, kind, seed):
    """(robot, task, arg or None) for every task of every robot, from `courtesy world`."""
    out = subprocess.run([courtesy, "world", "--kind", kind, "--seed", str(seed)],
                         check=True, capture_output=True, text=True).stdout
    robot, found = None, []
    for line in out.splitlines():
        m = re.match(r"  robot (\S+):", line)
        if m:
            robot = m.group(1)
            continue
        m = re.match(r"    [0-9.]+  (\S+)(?: (\S+))?$", line)
        if m and robot:
            found.append((robot, m.group(1), m.group(2)))
    if not found:
        sys.exit(f"`courtesy world --kind {kind} --seed {seed}` listed no tasks")
    return found


def check(args, kind, seed, robot, task, arg):
    d = tempfile.mkdtemp(prefix=f"fd-{kind}-{seed}-{task}-", dir=args.work)
    export = [args.courtesy, "world", "--kind", kind, "--seed", str(seed), "--task", task,
              "--robot", robot, "--export", d] + (["--arg", arg] if arg else [])
    r = {"world": kind, "seed": seed, "robot": robot, "task": task, "arg": arg}
    e = subprocess.run(export, capture_output=True, text=True)
    if e.returncode != 0:
        r["why"] = f"courtesy world --export failed: {e.stderr.strip()}"
        return r
    fd = [sys.executable, args.fast_downward]
    code, _, secs = run(fd + ["--translate", "domain.pddl", "problem.pddl"], args.translate_limit, d)
    r["translate_s"] = round(secs, 2)
    r["translated"] = code == 0
    if not r["translated"]:
        r["why"] = "translate timed out" if code is None else f"translate exit {code}"
        return r
    code, log, secs = run(fd + SEARCH + ["output.sas"], args.search_limit, d)
    r["search_s"] = round(secs, 2)
    cost = re.search(r"Plan cost: (\d+)", log)
    r["solved"] = code == 0 and cost is not None and os.path.exists(os.path.join(d, "sas_plan"))
    if not r["solved"]:
        r["why"] = ("search timed out" if code is None else
                    f"search exit {code}" if code != 0 else "no plan in Fast Downward's output")
        return r
    r["cost"] = int(cost.group(1))
    v = subprocess.run([args.courtesy, "validate", "--domain", "domain.pddl", "--problem",
                        "problem.pddl", "--plan", "sas_plan", "--json"],
                       cwd=d, capture_output=True, text=True)
    r["valid"] = v.returncode == 0 and json.loads(v.stdout).get("cost") == r["cost"]
    if not r["valid"]:
        r["why"] = f"plan invalid or its cost differs: {v.stdout.strip()}"
    return r


def check_all(args):
    jobs = [(kind, seed, *t) for kind in args.worlds.split(",")
            for seed in range(args.first_seed, args.first_seed + args.seeds)
            for t in tasks_of(args.courtesy, kind, seed)]
    print(f"{len(jobs)} problems" + (f"; kept in {args.work}" if args.keep else ""), file=sys.stderr)
    results = []
    pool = concurrent.futures.ThreadPoolExecutor(args.jobs)
    try:
        for i, r in enumerate(pool.map(lambda j: check(args, *j), jobs), 1):
            results.append(r)
            if "why" in r:
                print(f"{r['world']} seed {r['seed']} {r['task']} {r['arg'] or ''} by {r['robot']}: "
                      f"{r['why']}", flush=True)
            if i % 50 == 0:
                print(f"  {i}/{len(jobs)} checked", file=sys.stderr, flush=True)
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
    return results


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--courtesy", required=True)
    ap.add_argument("--fast-downward", required=True, help="path of fast-downward.py")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--worlds", default="home,restaurant")
    ap.add_argument("--translate-limit", type=float, default=10.0)
    ap.add_argument("--search-limit", type=float, default=20.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json", help="write every problem's figures to this file")
    ap.add_argument("--keep", action="store_true", help="keep the exported problems")
    args = ap.parse_args()
    args.courtesy = os.path.abspath(args.courtesy)
    args.fast_downward = os.path.abspath(args.fast_downward)
    args.work = tempfile.mkdtemp(prefix="fd-check-")
    try:
        results = check_all(args)
    except KeyboardInterrupt:
        stop_running()
        print("interrupted", file=sys.stderr)
        return 130
    finally:
        if not args.keep:
            shutil.rmtree(args.work, ignore_errors=True)
    for kind in args.worlds.split(","):
        rs = [r for r in results if r["world"] == kind]
        tr = sorted(r["translate_s"] for r in rs if r.get("translated"))
        line = f"{kind}: {len(rs)} problems, translated {len(tr)} (median {tr[len(tr) // 2]:.2f} s, " \
               f"max {tr[-1]:.2f} s)" if tr else f"{kind}: {len(rs)} problems, translated 0"
        solved = [r for r in rs if r.get("solved")]
        line += f"; lama-first solved {len(solved)} ({sum(r['valid'] for r in solved)} valid " \
                f"at the reported cost, search at most {max((r['search_s'] for r in solved), default=0):.2f} s)"
        print(line)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    return 0 if all("why" not in r for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
