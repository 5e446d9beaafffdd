#! /usr/bin/env python3
"""Table II of the paper as a Downward Lab experiment: `courtesy bench`, sharded.

One lab run per estimator x row x shard. Each run executes

    courtesy bench --world restaurant --robots ROW --sequences S --tasks-per-robot T
        --seed SEED --estimator E --shard K/N --out shard --threads 1
        --properties courtesy-properties.json [COURTESY_LAB_BENCH_ARGS]

in its own run directory (its stderr, the progress lines, goes to `bench.err`), under a
CPU time limit and a memory limit. The parse step copies every value of
`courtesy-properties.json` into the run's lab properties (nested objects flattened to
dotted keys) and sets `coverage` (1 or 0) and `error`: "success", or what went wrong:
courtesy's own word ("input-error", its message in `unexplained_errors`), "timeout",
"out-of-memory", "exitcode-N", "signal-SIGSEGV", "missing-properties", ... The fetch step
collects all runs into `<exp>-eval/properties`; the report step writes lab's AbsoluteReport
(`<exp>-eval/table2.html`); the summary step prints the sums over shards per estimator and
row, and writes them to `<exp>-eval/table2-sums.json` and the commands that merge each
row's shards to `<exp>-eval/merge.sh`.

Run it with the Python that has lab installed (`pip install lab`):

    python experiments/lab/table2.py            # list the steps
    python experiments/lab/table2.py --all      # every step
    python experiments/lab/table2.py 1 2        # build and start only (names work too)
    python experiments/lab/table2.py --slurm --all    # submit every step to Slurm

Options are environment variables, not flags, because lab parses the command line itself
and because on Slurm the later steps re-run this script with only a step name (the
COURTESY* variables are exported to those jobs):

    COURTESY                     courtesy binary (default: `courtesy` on PATH); resolved to an
                                 absolute path and copied into the experiment by the build
                                 step, so rebuilding it does not change queued runs
    COURTESY_LAB_DIR             experiment directory (default data/lab/table2 in the
                                 repository, which git ignores); results land in
                                 COURTESY_LAB_DIR-eval
    COURTESY_LAB_ROWS            rows, separated by spaces or ';', robots within a row by
                                 commas or '+' (default: the 7 rows of Table II,
                                 "cook cleaner server cook,cleaner cleaner,server
                                 cook,server cook,cleaner,server", the order of
                                 `courtesy bench --table2`: a row's robot order changes
                                 its task sequences)
    COURTESY_LAB_ESTIMATORS      comma-separated (default oracle,learned)
    COURTESY_LAB_SHARDS          shards per row and estimator (default 10)
    COURTESY_LAB_SEQUENCES       sequences per row, over all its shards (default 200)
    COURTESY_LAB_TASKS_PER_ROBOT tasks per robot in each sequence (default 10)
    COURTESY_LAB_SEED            first sequence's seed (default 0)
    COURTESY_LAB_BENCH_ARGS      more `courtesy bench` flags for every run, e.g. "--imagine"
    COURTESY_LAB_TIME_LIMIT      CPU seconds per run (default 14400; the wall-clock limit is
                                 lab's default, 1.5 times that)
    COURTESY_LAB_MEMORY_LIMIT    MiB of address space per run (default 4096)
    COURTESY_LAB_PROCESSES       runs in parallel with the local environment (default: cores)
    COURTESY_LAB_ENV             `local` (default) or `slurm` (the same as --slurm)

With Slurm (lab's SlurmEnvironment: one job per step, the runs as one array job; job files
and logs in COURTESY_LAB_DIR-grid-steps/):

    COURTESY_LAB_PARTITION       partition (default: none given, the cluster's default)
    COURTESY_LAB_QOS             quality of service (default: none given)
    COURTESY_LAB_SLURM_MEMORY    --mem-per-cpu (default: COURTESY_LAB_MEMORY_LIMIT + 512 MiB)
    COURTESY_LAB_SLURM_TIME      --time per array task (default: the runs it holds times
                                 their wall-clock limit, plus 5 minutes)
    COURTESY_LAB_SLURM_MAX_TASKS most array tasks; runs are grouped to fit (default 1000)
    COURTESY_LAB_SLURM_OPTIONS   extra "#SBATCH ..." lines, e.g. "#SBATCH --account=proj"
    COURTESY_LAB_SLURM_SETUP     bash lines run first in every job, e.g. "module load foo"
    COURTESY_LAB_EMAIL           mail address for the end of the last step

Merging a row's shards into the report an unsharded run writes: `bash <exp>-eval/merge.sh`,
or by hand `courtesy bench <the run's setting flags> --merge DIR... --out merged` over the
`shard` directories of that estimator's and row's runs (each run's `run_dir` is in
`<exp>-eval/properties`). See experiments/README.md.
"""

import hashlib
import json
import math
import multiprocessing
import os
import re
import shlex
import shutil
import signal
import sys
from collections import defaultdict
from pathlib import Path

from lab.environments import LocalEnvironment, SlurmEnvironment
from lab.experiment import ARGPARSER, Experiment
from lab.parser import Parser
from lab.reports import Attribute

try:
    from downward.reports.absolute import AbsoluteReport
except ImportError:  # lab without its `downward` package: no HTML report
    AbsoluteReport = None

TABLE2_ROWS = [
    "cook",
    "cleaner",
    "server",
    "cook,cleaner",
    "cleaner,server",
    "cook,server",
    "cook,cleaner,server",
]
WORLD = "restaurant"
PROPERTIES_FILE = "courtesy-properties.json"
STDERR_FILE = "bench.err"
COMMAND_NAME = "bench"
POLICY_ORDER = ["myopic", "selfish", "courteous"]

# Lab's own run properties and the ones this script sets: values of the same name in
# courtesy's JSON are kept as `courtesy_<name>` instead of replacing them.
RESERVED = {
    "id",
    "run_dir",
    "algorithm",
    "domain",
    "problem",
    "unexplained_errors",
    "error",
    "coverage",
    "node",
    "experiment_file",
    "row",
    "robots",
    "requested_sequences",
    "shard_index",
    "shards",
    "base_seed",
    "tasks_per_robot",
    "bench_args",
}


def fail(message):
    sys.exit(f"table2.py: {message}")


def env_int(name, default, minimum=1):
    text = os.environ.get(name, "").strip()
    if not text:
        return default
    try:
        value = int(text)
    except ValueError:
        fail(f"{name}={text!r} is not an integer")
    if value < minimum:
        fail(f"{name}={value} must be at least {minimum}")
    return value


def env_list(name, default, separators):
    text = os.environ.get(name, "").strip()
    if not text:
        return list(default)
    items = [item.strip() for item in re.split(separators, text) if item.strip()]
    if not items:
        fail(f"{name}={text!r} names nothing")
    return items


def resolve_binary(name):
    """An absolute path for COURTESY: a path as given, or a bare name looked up on PATH."""
    if os.sep in name:
        return os.path.abspath(name)
    found = shutil.which(name)
    return os.path.abspath(found) if found else name


def sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def row_label(row):
    """`cook,server` -> `cook+server`, the form courtesy names its rows in."""
    return "+".join(row.split(","))


# ---------------------------------------------------------------------------------------
# Parsing a run


def _flatten(value, prefix, out):
    scalar = (str, int, float, bool, type(None))
    if isinstance(value, dict):
        for key, item in value.items():
            _flatten(item, f"{prefix}.{key}" if prefix else str(key), out)
    elif isinstance(value, list) and not all(isinstance(x, scalar) for x in value):
        for index, item in enumerate(value):
            _flatten(item, f"{prefix}.{index}", out)
    else:
        out[prefix] = value


def _read_text(path):
    try:
        return Path(path).read_text(errors="replace")
    except OSError:
        return ""


def _stderr_tail(lines=15):
    """The end of courtesy's stderr without its progress lines."""
    progress = re.compile(r"^\[[^\]]*\] (\d+/\d+ sequences|resuming:)")
    text = [
        line
        for line in _read_text(STDERR_FILE).splitlines()
        if line.strip() and not progress.match(line)
    ]
    return "\n".join(text[-lines:])


def exit_outcome(code):
    """`exitcode-2`, or for a process a signal ended (a negative code) `signal-SIGSEGV`."""
    if code < 0:
        try:
            return f"signal-{signal.Signals(-code).name}"
        except ValueError:
            return f"signal-{-code}"
    return f"exitcode-{code}"


def parse_courtesy_properties(content, props):
    """Lab parser function, run in the run directory after the driver.log patterns."""
    static = {}
    if Path("static-properties").is_file():
        static = json.loads(_read_text("static-properties") or "{}")
    exit_code = props.get("bench_exit_code")
    limit_hit = props.get("bench_limit_hit")
    stderr = _read_text(STDERR_FILE)
    props["coverage"] = 0

    if not Path(PROPERTIES_FILE).is_file():
        if limit_hit or exit_code == -24:  # lab's monitor, or RLIMIT_CPU's SIGXCPU
            props["error"] = "timeout"
        elif re.search(r"memory allocation of \d+ bytes failed|failed to allocate", stderr):
            props["error"] = "out-of-memory"
        elif not Path("driver.log").is_file():
            props["error"] = "not-started"
        elif exit_code is None:
            props["error"] = "no-exit-code"
        elif exit_code != 0:
            props["error"] = exit_outcome(exit_code)
        else:
            props["error"] = "missing-properties"
        if props["error"] not in ("timeout", "out-of-memory"):
            props.add_unexplained_error(
                f"{PROPERTIES_FILE} is missing ({props['error']}); "
                f"{STDERR_FILE} ends:\n{_stderr_tail()}"
            )
        return

    try:
        data = json.loads(content)
    except ValueError as err:
        data = err
    if not isinstance(data, dict):
        props["error"] = "invalid-properties"
        props.add_unexplained_error(f"{PROPERTIES_FILE} is not a JSON object: {data}")
        return

    flat = {}
    _flatten(data, "", flat)
    for key, value in flat.items():
        if key in ("error", "coverage"):
            continue
        props[f"courtesy_{key}" if key in RESERVED else key] = value

    error = None
    courtesy_error = data.get("error")
    if courtesy_error not in (None, "", "success"):
        # courtesy names what went wrong lab's way ("input-error"), its message apart.
        token = str(courtesy_error)
        error = token if re.fullmatch(r"[\w.+-]{1,40}", token) else "bench-error"
        message = data.get("error_message") or token
        props.add_unexplained_error(f"courtesy bench: {error}: {message}")
    elif exit_code not in (None, 0):
        error = "timeout" if (limit_hit or exit_code == -24) else exit_outcome(exit_code)
        if error != "timeout":
            props.add_unexplained_error(
                f"courtesy bench exited with {exit_code}; {STDERR_FILE} ends:\n"
                f"{_stderr_tail()}"
            )
    elif data.get("coverage", 1) != 1:
        error = "no-coverage"
        props.add_unexplained_error(
            f"{PROPERTIES_FILE} has coverage {data.get('coverage')!r} and no error"
        )

    # The properties must be of this run's setting.
    expected = {} if error else {
        "estimator": static.get("algorithm"),
        "shard": f"{static.get('shard_index')}/{static.get('shards')}",
        "world": WORLD,
    }
    for key, want in expected.items():
        if key in data and static and data[key] != want:
            error = error or "wrong-setting"
            props.add_unexplained_error(
                f"{PROPERTIES_FILE} has {key}={data[key]!r}, the run asked for {want!r}"
            )

    props["error"] = error or "success"
    props["coverage"] = int(error is None)


def make_parser():
    parser = Parser()
    parser.add_pattern("node", r"node: (.+)\n", type=str, file="driver.log")
    parser.add_pattern(
        "bench_exit_code", rf"{COMMAND_NAME} exit code: (-?\d+)", type=int, file="driver.log"
    )
    parser.add_pattern(
        "bench_wall_clock_time",
        rf"{COMMAND_NAME} wall-clock time: ([\d.]+)s",
        type=float,
        file="driver.log",
    )
    parser.add_pattern(
        "bench_cpu_time", rf"{COMMAND_NAME} CPU time: ([\d.]+)s", type=float, file="driver.log"
    )
    parser.add_pattern(
        "bench_limit_hit",
        rf"{COMMAND_NAME} exceeded (CPU|wall-clock) time limit",
        type=str,
        file="driver.log",
    )
    parser.add_function(parse_courtesy_properties, file=PROPERTIES_FILE)
    return parser


# ---------------------------------------------------------------------------------------
# Reports


def _load_eval_properties(eval_dir):
    path = Path(eval_dir) / "properties"
    if not path.is_file():
        print(f"table2.py: {path} is missing: run the fetch step first", file=sys.stderr)
        return None
    return json.loads(path.read_text())


def _policies(runs):
    """Policies with a flat `<policy>_total_cost` (myopic, selfish, courteous first)."""
    names = set()
    for run in runs:
        for key, value in run.items():
            match = re.fullmatch(r"([A-Za-z0-9_]+)_total_cost", key)
            if match and not key.startswith("mean_") and isinstance(value, int | float):
                names.add(match.group(1))
    return [p for p in POLICY_ORDER if p in names] + sorted(names - set(POLICY_ORDER))


def summarise(eval_dir):
    """Print and write `table2-sums.json`: per estimator and row, the sums over shards."""
    props = _load_eval_properties(eval_dir)
    if props is None:
        return True
    groups = defaultdict(list)
    for run in props.values():
        groups[(run["algorithm"], run["row"])].append(run)
    policies = _policies(props.values())
    estimator_order = {e: i for i, e in enumerate(ESTIMATORS)}
    row_order = {row_label(r): i for i, r in enumerate(ROWS)}
    keys = sorted(
        groups,
        key=lambda k: (estimator_order.get(k[0], 99), row_order.get(k[1], 99), k),
    )

    header = ["estimator", "row", "runs ok", "sequences"] + [
        f"{p} sum (mean)" for p in policies
    ]
    lines, sums, incomplete, merges = [], [], [], []
    for estimator, row in keys:
        runs = groups[(estimator, row)]
        ok = [run for run in runs if run.get("coverage") == 1]
        shards = max(run.get("shards", 0) for run in runs)
        wanted = max(run.get("requested_sequences", 0) for run in runs)
        sequences = sum(run.get("sequences", 0) for run in ok)
        entry = {
            "estimator": estimator,
            "row": row,
            "runs": len(runs),
            "runs_ok": len(ok),
            "shards": shards,
            "sequences": sequences,
            "requested_sequences": wanted,
        }
        cells = [estimator, row, f"{len(ok)}/{shards}", f"{sequences}/{wanted}"]
        for policy in policies:
            total = sum(run.get(f"{policy}_total_cost", 0) for run in ok)
            mean = total / sequences if sequences else float("nan")
            entry[f"{policy}_total_cost"] = total
            entry[f"{policy}_mean_total_cost"] = mean
            cells.append(f"{total:.1f} ({mean:.1f})")
        entry["shard_dirs"] = [
            os.path.join(exp.path, run["run_dir"], "shard")
            for run in sorted(runs, key=lambda r: r.get("shard_index", 0))
        ]
        if len(ok) != shards or sequences != wanted:
            incomplete.append(f"{estimator} {row}")
            merges.append(f"# {estimator} {row}: incomplete, not merged")
        else:
            out = os.path.join(eval_dir, "merged", f"{estimator}-{row}")
            merges.append(merge_command(runs[0], entry["shard_dirs"], out))
        sums.append(entry)
        lines.append(cells)

    # An estimator with every row of Table II, complete: all of them in one `--table2` merge.
    table2_rows = {row_label(r) for r in TABLE2_ROWS}
    for estimator in sorted({e for e, _ in keys}, key=lambda e: estimator_order.get(e, 99)):
        entries = [e for e in sums if e["estimator"] == estimator]
        rows_here = {e["row"] for e in entries}
        if rows_here == table2_rows and not any(
            i.startswith(f"{estimator} ") for i in incomplete
        ):
            run = groups[(estimator, entries[0]["row"])][0]
            dirs = [d for e in entries for d in e["shard_dirs"]]
            out = os.path.join(eval_dir, "merged", f"{estimator}-table2")
            merges.append(merge_command(run, dirs, out, table2=True))

    widths = [max(len(str(c)) for c in col) for col in zip(header, *lines, strict=True)]
    print(f"Table II, sums over shards ({eval_dir}):")
    for cells in [header] + lines:
        print("  ".join(str(c).ljust(w) for c, w in zip(cells, widths, strict=True)).rstrip())
    out = Path(eval_dir) / "table2-sums.json"
    out.write_text(json.dumps(sums, indent=2) + "\n")
    script = Path(eval_dir) / "merge.sh"
    script.write_text(
        "#!/usr/bin/env bash\n"
        "# Written by experiments/lab/table2.py (summary step): joins each row's shards into\n"
        "# the report an unsharded `courtesy bench` of the same settings writes, in merged/;\n"
        "# an estimator with all of Table II's rows also into one `--table2` report.\n"
        "set -euo pipefail\n" + "\n".join(merges) + "\n"
    )
    print(f"Wrote {out} and {script} (`bash {script}` merges the shards)")
    if incomplete:
        print(
            f"Incomplete (failed runs or missing sequences): {', '.join(incomplete)}",
            file=sys.stderr,
        )
        return True
    return False


def merge_command(run, shard_dirs, out, table2=False):
    """`courtesy bench <the run's setting flags> --merge DIR... --out OUT`: the run's row, or
    with `table2` every row of Table II (the shards of all of them in `shard_dirs`)."""
    binary = os.path.join(exp.path, "courtesy")  # the copy the runs ran
    if not os.path.isfile(binary):
        binary = COURTESY
    words = [binary, "bench", "--world", run.get("domain", WORLD)]
    words += ["--table2"] if table2 else ["--robots", run["robots"]]
    words += ["--sequences", str(run["requested_sequences"])]
    words += ["--tasks-per-robot", str(run["tasks_per_robot"]), "--seed", str(run["base_seed"])]
    words += ["--estimator", run["algorithm"], *run.get("bench_args", [])]
    words += ["--merge", *shard_dirs, "--out", out]
    return " ".join(shlex.quote(w) for w in words)


def absolute_report(eval_dir, outfile):
    """Lab's AbsoluteReport over coverage, error and the flat per-policy total costs."""
    props = _load_eval_properties(eval_dir)
    if props is None:
        return True
    attributes = [
        "coverage",
        "error",
        Attribute("sequences", absolute=True, min_wins=False),
        Attribute("total_time", min_wins=True),
        Attribute("wall_s", min_wins=True),
    ]
    attributes += [
        Attribute(f"{p}_total_cost", min_wins=True) for p in _policies(props.values())
    ]
    present = {key for run in props.values() for key in run}
    attributes = [a for a in attributes if str(a) in present]
    report = AbsoluteReport(attributes=attributes, filter_algorithm=ESTIMATORS)
    report(eval_dir, outfile)
    return False


# ---------------------------------------------------------------------------------------
# Environments


class CourtesySlurmEnvironment(SlurmEnvironment):
    """Lab's generic SlurmEnvironment with this script's settings.

    A `#SBATCH --option=` line whose value is empty (no partition or QOS given) is left
    out, so Slurm uses the cluster's default.
    """

    DEFAULT_PARTITION = ""
    DEFAULT_QOS = ""
    DEFAULT_TIME_LIMIT_PER_TASK = ""
    DEFAULT_MEMORY_PER_CPU = ""
    MAX_TASKS = 1000

    def _get_job_header(self, step, is_last):
        header = super()._get_job_header(step, is_last)
        empty = re.compile(r"#SBATCH --[\w-]+=\s*")
        return "\n".join(line for line in header.splitlines() if not empty.fullmatch(line))


def make_environment(num_runs, time_limit, memory_limit):
    kind = os.environ.get("COURTESY_LAB_ENV", "local").strip() or "local"
    if "--slurm" in sys.argv[1:]:
        kind = "slurm"
    if kind == "local":
        cores = multiprocessing.cpu_count()
        processes = env_int("COURTESY_LAB_PROCESSES", cores)
        return LocalEnvironment(processes=min(processes, cores))
    if kind != "slurm":
        fail(f"COURTESY_LAB_ENV={kind!r}: use `local` or `slurm`")

    max_tasks = env_int("COURTESY_LAB_SLURM_MAX_TASKS", CourtesySlurmEnvironment.MAX_TASKS)
    runs_per_task = math.ceil(num_runs / max_tasks)
    wall_limit = max(30, time_limit * 1.5)  # lab's default wall-clock limit
    minutes = math.ceil((runs_per_task * wall_limit + 300) / 60)
    env = CourtesySlurmEnvironment(
        partition=os.environ.get("COURTESY_LAB_PARTITION", "").strip(),
        qos=os.environ.get("COURTESY_LAB_QOS", "").strip(),
        time_limit_per_task=os.environ.get("COURTESY_LAB_SLURM_TIME", "").strip()
        or str(minutes),
        memory_per_cpu=os.environ.get("COURTESY_LAB_SLURM_MEMORY", "").strip()
        or f"{memory_limit + 512}M",
        cpus_per_task=1,
        email=os.environ.get("COURTESY_LAB_EMAIL") or None,
        extra_options=os.environ.get("COURTESY_LAB_SLURM_OPTIONS") or None,
        setup=os.environ.get("COURTESY_LAB_SLURM_SETUP") or None,
        # The later steps re-run this script on a node: it must see the same settings.
        export=["PATH"] + sorted(v for v in os.environ if v.startswith("COURTESY")),
    )
    env.MAX_TASKS = max_tasks
    return env


# ---------------------------------------------------------------------------------------
# The experiment

COURTESY_GIVEN = os.environ.get("COURTESY", "").strip() or "courtesy"
COURTESY = resolve_binary(COURTESY_GIVEN)
# `cook+server` (courtesy's name of the row) means `cook,server` too.
ROWS = [
    row.replace("+", ",") for row in env_list("COURTESY_LAB_ROWS", TABLE2_ROWS, r"[\s;]+")
]
ESTIMATORS = env_list("COURTESY_LAB_ESTIMATORS", ["oracle", "learned"], r"[\s,]+")
SHARDS = env_int("COURTESY_LAB_SHARDS", 10)
SEQUENCES = env_int("COURTESY_LAB_SEQUENCES", 200)
TASKS_PER_ROBOT = env_int("COURTESY_LAB_TASKS_PER_ROBOT", 10)
SEED = env_int("COURTESY_LAB_SEED", 0, minimum=0)
BENCH_ARGS = shlex.split(os.environ.get("COURTESY_LAB_BENCH_ARGS", ""))
TIME_LIMIT = env_int("COURTESY_LAB_TIME_LIMIT", 4 * 3600)
MEMORY_LIMIT = env_int("COURTESY_LAB_MEMORY_LIMIT", 4096)
# Under the repository's data/, which git ignores.
EXP_DIR = os.environ.get("COURTESY_LAB_DIR", "").strip() or str(
    Path(__file__).resolve().parents[2] / "data" / "lab" / "table2"
)

if SHARDS > SEQUENCES:
    fail(f"{SHARDS} shards of {SEQUENCES} sequences: some shards would be empty")
if len(set(ROWS)) != len(ROWS) or len(set(ESTIMATORS)) != len(ESTIMATORS):
    fail("a row or an estimator is named twice")
for flag in ("--shard", "--out", "--properties", "--threads", "--merge", "--table2"):
    if any(arg == flag or arg.startswith(flag + "=") for arg in BENCH_ARGS):
        fail(f"COURTESY_LAB_BENCH_ARGS must not set {flag}: the experiment sets it")
if not os.path.isfile(COURTESY):
    print(
        f"table2.py: warning: COURTESY={COURTESY_GIVEN!r} is not a file "
        f"(the build step will fail)",
        file=sys.stderr,
    )

ARGPARSER.description = __doc__
ARGPARSER.add_argument(
    "--slurm", action="store_true", help="submit the steps to Slurm (COURTESY_LAB_ENV=slurm)"
)

exp = Experiment(
    path=EXP_DIR,
    environment=make_environment(
        len(ROWS) * len(ESTIMATORS) * SHARDS, TIME_LIMIT, MEMORY_LIMIT
    ),
)
# The binary is copied into the experiment directory when it is built.
exp.add_resource("courtesy", COURTESY, dest="courtesy")
exp.add_parser(make_parser())
for key, value in {
    "world": WORLD,
    "rows": [row_label(r) for r in ROWS],
    "estimators": ESTIMATORS,
    "shards": SHARDS,
    "requested_sequences": SEQUENCES,
    "tasks_per_robot": TASKS_PER_ROBOT,
    "base_seed": SEED,
    "bench_args": BENCH_ARGS,
    "time_limit": TIME_LIMIT,
    "memory_limit": MEMORY_LIMIT,
    "courtesy_source": COURTESY,
    "courtesy_sha256": sha256(COURTESY) if os.path.isfile(COURTESY) else None,
}.items():
    exp.set_property(key, value)

for estimator in ESTIMATORS:
    for row in ROWS:
        label = row_label(row)
        for k in range(1, SHARDS + 1):
            shard = f"shard-{k}-of-{SHARDS}"
            run = exp.add_run()
            run.add_command(
                COMMAND_NAME,
                # `exec` keeps courtesy the process lab limits; its stderr (progress lines)
                # goes to bench.err, not to run.err, which lab would count as an error.
                ["bash", "-c", f'exec "$0" "$@" 2> {STDERR_FILE}', "{courtesy}", "bench"]
                + ["--world", WORLD, "--robots", row]
                + ["--sequences", str(SEQUENCES), "--tasks-per-robot", str(TASKS_PER_ROBOT)]
                + ["--seed", str(SEED), "--estimator", estimator]
                + ["--shard", f"{k}/{SHARDS}", "--out", "shard", "--threads", "1"]
                + ["--properties", PROPERTIES_FILE]
                + BENCH_ARGS,
                time_limit=TIME_LIMIT,
                memory_limit=MEMORY_LIMIT,
            )
            run.set_property("id", [estimator, label, shard])
            run.set_property("algorithm", estimator)
            run.set_property("domain", WORLD)
            run.set_property("problem", f"{label}-{shard}")
            run.set_property("row", label)
            run.set_property("robots", row)
            run.set_property("shard_index", k)
            run.set_property("shards", SHARDS)
            run.set_property("requested_sequences", SEQUENCES)
            run.set_property("tasks_per_robot", TASKS_PER_ROBOT)
            run.set_property("base_seed", SEED)
            run.set_property("bench_args", BENCH_ARGS)

exp.add_step("build", exp.build)
exp.add_step("start", exp.start_runs)
exp.add_step("parse", exp.parse)
# merge=False: replace an earlier eval dir instead of asking on stdin.
exp.add_fetcher(name="fetch", merge=False)
if AbsoluteReport is not None:
    exp.add_step(
        "report", absolute_report, exp.eval_dir, os.path.join(exp.eval_dir, "table2.html")
    )
exp.add_step("summary", summarise, exp.eval_dir)

if __name__ == "__main__":
    exp.run_steps()
