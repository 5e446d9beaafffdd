#!/usr/bin/env bash
# Fuzzes with cargo-fuzz (libFuzzer) the three ways input reaches the planner:
#   pddl      text -> parse -> ground (bounded) -> search (bounded) -> validate every plan found
#   scenario  a shared link's text form -> scenario -> edited world -> robots and tasks checked
#   edits     a world -> a sequence of edits from its own vocabulary -> exported PDDL read back
#
#   bash scripts/fuzz.sh [SECONDS per target, default 60] [TARGET ...]
#   FUZZ_SEED=N bash scripts/fuzz.sh ...    # libFuzzer's seed (default 0: a random one)
#
# Installs cargo-fuzz when missing, seeds each target's corpus from the repository's own files,
# and fails (exit 1) on the first crash, whose input libFuzzer saves under fuzz/artifacts/TARGET/.
# The last line per target gives its executions. No sanitizer: the code is safe Rust, a target
# runs three to five times faster without AddressSanitizer, and the machine's stable toolchain
# builds it (AddressSanitizer needs nightly: `cargo +nightly fuzz run TARGET`).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(pddl scenario edits)

command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked --version 0.13.2 --debug

# Seeds: every fixture problem on its own (read against the fixed kitchen domain) and every IPC
# task as domain NUL problem; scenario links of the docs and tests; a few edit byte strings.
seed() { # target name < content
    mkdir -p "fuzz/corpus/$1"
    cat > "fuzz/corpus/$1/$2"
}
for p in tests/fixtures/*/problem.pddl tests/fixtures/broken/*.pddl; do
    seed pddl "fixture-$(echo "$p" | tr '/' '-')" < "$p"
done
while IFS=, read -r domain problem domain_file problem_file _; do
    [ "$domain" = domain ] && continue
    { cat "tests/ipc/$domain/$domain_file"; printf '\0'; cat "tests/ipc/$domain/$problem_file"; } |
        seed pddl "ipc-$domain-$problem"
done < tests/ipc/instances.csv
i=0
grep -rhoE "w=(restaurant|home)&s=[0-9]+[^\"' )\`]*" docs tests crates web README.md | sort -u |
    while read -r link; do i=$((i + 1)); printf '%s' "$link" | seed scenario "link-$i"; done
for s in 0 1 2 3 17 42; do
    printf '%s' "$s" | sha256sum | cut -c1-64 | seed edits "bytes-$s"
done

for t in "${targets[@]}"; do
    echo "== fuzz $t for ${seconds} s"
    log=$(mktemp)
    if ! cargo fuzz run --sanitizer none -O "$t" "fuzz/corpus/$t" -- \
        -max_total_time="$seconds" -seed="${FUZZ_SEED:-0}" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 > "$log" 2>&1; then
        grep -m1 -A4 "panicked" "$log" || tail -40 "$log"
        echo "fuzz $t: a crash, saved under fuzz/artifacts/$t/" >&2
        exit 1
    fi
    runs=$(grep -oE '^stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
    echo "fuzz $t: $runs executions in ${seconds} s, no crash"
    rm -f "$log"
done
