#!/usr/bin/env python3
"""Which tasks of Table II's sequences cost nothing, by row and by task kind.

A task costs nothing when its goal already holds and none of its robot's tasks needs doing
(`domains/README.md`, *Assignment*). Runs `courtesy simulate --json` for every robot subset of
the restaurant on the given seeds (myopic by default: the cheapest policy, and the one whose
states the others start from) and counts the steps of cost 0 that did not fail.

    python3 scripts/zero-cost-tasks.py target/release/courtesy --seed 0 --sequences 20
"""

import argparse
import collections
import json
import subprocess
import sys

ROWS = ["cook", "cleaner", "server", "cook,cleaner", "cleaner,server", "cook,server", "cook,server,cleaner"]


def steps(courtesy, robots, seed, tasks_per_robot, policy):
    command = [courtesy, "simulate", "--world", "restaurant", "--robots", robots, "--seed", str(seed),
               "--tasks-per-robot", str(tasks_per_robot), "--policy", policy, "--json"]
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"{' '.join(command)} failed:\n{run.stderr}")
    return json.loads(run.stdout)["steps"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("courtesy", help="the courtesy binary")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--sequences", type=int, default=20)
    parser.add_argument("--tasks-per-robot", type=int, default=10)
    parser.add_argument("--policy", default="myopic")
    args = parser.parse_args()
    all_zero = all_tasks = 0
    print(f"{'robots':22} {'cost nothing':>16}  by task")
    for robots in ROWS:
        kinds, zero, tasks = collections.Counter(), 0, 0
        for seed in range(args.seed, args.seed + args.sequences):
            for step in steps(args.courtesy, robots, seed, args.tasks_per_robot, args.policy):
                tasks += 1
                if step["cost"] == 0 and not step["failed"]:
                    zero += 1
                    kinds[step["task"].split()[0]] += 1
        all_zero, all_tasks = all_zero + zero, all_tasks + tasks
        by_kind = ", ".join(f"{k} {n}" for k, n in kinds.most_common()) or "-"
        print(f"{robots:22} {zero:>5} / {tasks:<4} {100 * zero / tasks:4.1f}%  {by_kind}")
    print(f"{'every row':22} {all_zero:>5} / {all_tasks:<4} {100 * all_zero / all_tasks:4.1f}%")


if __name__ == "__main__":
    main()
