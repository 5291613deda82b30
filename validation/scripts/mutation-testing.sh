#!/usr/bin/env bash
# Mutation testing of latcon's kernels with cargo-mutants (issue 25 item 4;
# results and how to read them: docs/mutation-testing.md).
#
# What it does:
#   * lists cargo-mutants' mutants of the kernel files (lattice/src,
#     fem/src/stretching, fem/src/bending, src/energy, ribbon/src; not
#     src/energy/testing.rs, the finite-difference helpers the tests use);
#   * draws two random samples stratified by file with stated seeds
#     (validation/scripts/mutation_sample.py): oracle (a) N_A mutants
#     (default 150), oracle (b) N_B mutants (default 40);
#   * oracle (a): the mutated crate's own tests (cargo-mutants' default);
#   * oracle (b): the quick report's checks — tests/report_oracle.rs with
#     LATCON_REPORT_ORACLE=<the ids that hold under the true model>, a file
#     this script records from the unmutated tree first; a mutant is killed
#     when one of them stops holding;
#   * runs the samples in batches of BATCH mutants (default 5), one
#     cargo-mutants invocation per batch, one mutant at a time (--in-place
#     runs them one by one, as -j 1 would), appending each mutant's
#     outcome to validation/scripts/mutation-results/<oracle>/outcomes.tsv
#     (name, file, outcome, build s, test s) and what killed it to
#     .../<oracle>/evidence.tsv. A rerun skips every mutant already in
#     outcomes.tsv: stop it at any time (or let a session end) and run the
#     same command again to resume.
#
# The mutants are applied in place (--in-place) in a scratch git worktree,
# detached at the commit under test (recorded in mutation-results/commit),
# so its target/ directory is reused by every batch and every session; the
# worktree is reset to that commit before each batch (a batch killed
# mid-mutant leaves nothing behind).
#
# Usage:
#   validation/scripts/mutation-testing.sh run a     # oracle (a), resumable
#   validation/scripts/mutation-testing.sh run b     # oracle (b), resumable
#   validation/scripts/mutation-testing.sh score     # counts and score lines
#   validation/scripts/mutation-testing.sh sample    # (re)draw the samples only
#   validation/scripts/mutation-testing.sh time NAME ORACLE  # one mutant, not recorded
#   AT_COMMIT=<rev> ... time NAME ORACLE  # the same at another commit (a
#                          survivor re-run after the test that kills it)
#
# Environment (defaults in brackets):
#   LATCON_MUTANTS_TREE    scratch worktree [<repo>/../latcon-mutants-tree]
#   LATCON_MUTANTS_COMMIT  commit to test on a first run [HEAD]; later runs
#                          use mutation-results/commit
#   N_A, N_B               sample sizes [150, 40]
#   SEED_A, SEED_B         sample seeds [25041, 25042]
#   BATCH                  mutants per cargo-mutants invocation [5]
#   DEADLINE               a `date -d` time: start no batch after it [none]
#   TIMEOUT_A, TIMEOUT_B   test timeout per mutant, s [600, 600]
#   BUILD_TIMEOUT          build timeout per mutant, s [1800]
# Needs: cargo-mutants (cargo install --locked cargo-mutants), python3.

set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(git -C "$here" rev-parse --show-toplevel)"
results="$here/mutation-results"
helper="$here/mutation_sample.py"
tree="${LATCON_MUTANTS_TREE:-$(dirname "$repo")/latcon-mutants-tree}"
N_A="${N_A:-150}"
N_B="${N_B:-40}"
SEED_A="${SEED_A:-25041}"
SEED_B="${SEED_B:-25042}"
BATCH="${BATCH:-5}"
TIMEOUT_A="${TIMEOUT_A:-600}"
TIMEOUT_B="${TIMEOUT_B:-600}"
BUILD_TIMEOUT="${BUILD_TIMEOUT:-1800}"

files=(-f 'lattice/src/**' -f 'fem/src/stretching/**' -f 'fem/src/bending/**'
       -f 'src/energy/**' -f 'ribbon/src/**' -e 'src/energy/testing.rs')

log() { echo "mutation-testing: $*" >&2; }

commit_under_test() {
    if [[ -n "${AT_COMMIT:-}" ]]; then
        git -C "$repo" rev-parse "$AT_COMMIT"
    elif [[ -f "$results/commit" ]]; then
        cat "$results/commit"
    else
        git -C "$repo" rev-parse "${LATCON_MUTANTS_COMMIT:-HEAD}"
    fi
}

# The scratch worktree at the commit under test, with no mutation left in it.
prepare_tree() {
    local commit
    commit="$(commit_under_test)"
    if [[ ! -d "$tree" ]]; then
        log "creating the scratch worktree $tree at $commit"
        git -C "$repo" worktree add --detach "$tree" "$commit" >&2
    fi
    git -C "$tree" reset --quiet --hard "$commit"
    mkdir -p "$results"
    [[ -n "${AT_COMMIT:-}" || -f "$results/commit" ]] || echo "$commit" >"$results/commit"
}

# Both samples, drawn once from the listing at the commit under test.
draw_samples() {
    prepare_tree
    if [[ -f "$results/sample-a.txt" && -f "$results/sample-b.txt" ]]; then
        return
    fi
    local list
    list="$(mktemp)"
    (cd "$tree" && cargo mutants --workspace --list --json "${files[@]}") >"$list"
    python3 "$helper" sample "$list" "$N_A" "$SEED_A" "$results/sample-a.txt"
    python3 "$helper" sample "$list" "$N_B" "$SEED_B" "$results/sample-b.txt"
    rm -f "$list"
    log "samples drawn: $(head -1 "$results/sample-a.txt"); $(head -1 "$results/sample-b.txt")"
}

# The ids that hold in the quick report of the unmutated tree (oracle b).
record_holds() {
    local holds="$results/true-model-holds.txt"
    [[ -f "$holds" ]] && return
    prepare_tree
    log "recording the checks that hold under the true model"
    (cd "$tree" && LATCON_REPORT_ORACLE_RECORD="$holds" \
        cargo test -q -p latcon-cli --test report_oracle -- --nocapture) >&2
    log "checking the oracle passes on the unmutated tree"
    (cd "$tree" && LATCON_REPORT_ORACLE="$holds" \
        cargo test -q -p latcon-cli --test report_oracle -- --nocapture) >&2
}

# cargo-mutants options of an oracle.
oracle_args() {
    case "$1" in
        a) echo "--timeout $TIMEOUT_A" ;;
        b) echo "--timeout $TIMEOUT_B --test-package latcon-cli -C --test=report_oracle" ;;
        *) log "unknown oracle $1 (a or b)"; exit 2 ;;
    esac
}

# Runs the mutants named in file $2 with oracle $1 into output dir $3.
run_batch() {
    local oracle="$1" batch="$2" out="$3"
    local -a re=() only=()
    while IFS= read -r r; do re+=(-F "$r"); done < <(python3 "$helper" regexes "$batch")
    # cargo-mutants 27.1 applies -F/-E to every genre but "delete field"
    # (StructField) mutants, which only --file limits: name just the
    # batch's files, so those come along only with a batch in their file
    # (recorded, not counted: the score counts the sample's names)
    while IFS= read -r f; do only+=(-f "$f"); done < <(cut -d: -f1 "$batch" | sort -u)
    prepare_tree
    rm -rf "$out"
    local rc=0
    # shellcheck disable=SC2046 # oracle_args is a list of options
    (cd "$tree" && LATCON_REPORT_ORACLE="$results/true-model-holds.txt" \
        cargo mutants --workspace --in-place --baseline skip --no-shuffle \
        --build-timeout "$BUILD_TIMEOUT" --colors never -o "$out" \
        "${only[@]}" "${re[@]}" $(oracle_args "$oracle")) >&2 || rc=$?
    git -C "$tree" reset --quiet --hard "$(commit_under_test)"
    # 0 all caught, 2 some missed, 3 some timed out; others are errors
    case "$rc" in
        0 | 2 | 3) ;;
        *) log "cargo mutants exited $rc (see $out/mutants.out)"; return "$rc" ;;
    esac
}

run_oracle() {
    local oracle="$1"
    draw_samples
    [[ "$oracle" == b ]] && record_holds
    local dir="$results/$oracle"
    mkdir -p "$dir"
    local sample="$results/sample-$oracle.txt"
    local out="$tree/mutants-out-$oracle"
    local deadline=""
    [[ -n "${DEADLINE:-}" ]] && deadline="$(date -d "$DEADLINE" +%s)"
    while :; do
        if [[ -n "$deadline" && "$(date +%s)" -ge "$deadline" ]]; then
            log "deadline $DEADLINE reached: stopping (rerun to resume)"
            break
        fi
        local batch="$dir/.batch"
        python3 "$helper" todo "$sample" "$dir/outcomes.tsv" "$BATCH" >"$batch"
        if [[ ! -s "$batch" ]]; then
            log "oracle $oracle: every sampled mutant has been run"
            rm -f "$batch"
            break
        fi
        log "oracle $oracle: batch of $(wc -l <"$batch") from $(head -c 80 "$batch")…"
        run_batch "$oracle" "$batch" "$out"
        python3 "$helper" record "$out/mutants.out/outcomes.json" "$out/mutants.out/log" \
            "$oracle" "$dir/outcomes.tsv" "$dir/evidence.tsv"
        # a name cargo-mutants did not generate would be retried for ever
        while IFS= read -r name; do
            if ! cut -f1 "$dir/outcomes.tsv" | grep -qxF -- "$name"; then
                printf '%s\t?\tnot-generated\t0\t0\n' "$name" >>"$dir/outcomes.tsv"
                log "not generated at this commit: $name"
            fi
        done <"$batch"
        rm -rf "$out" "$batch"
        python3 "$helper" score "$dir/outcomes.tsv" "$sample" "$(label "$oracle")" >&2
    done
}

label() {
    case "$1" in
        a) echo "crate tests" ;;
        b) echo "report checks, sample" ;;
    esac
}

case "${1:-}" in
    run) run_oracle "${2:?oracle a or b}" ;;
    sample) draw_samples ;;
    score)
        for o in a b; do
            python3 "$helper" score "$results/$o/outcomes.tsv" "$results/sample-$o.txt" "$(label "$o")"
        done
        ;;
    time)
        # one mutant, timed, not recorded: time NAME ORACLE
        name="${2:?mutant name}"
        oracle="${3:-a}"
        draw_samples
        [[ "$oracle" == b ]] && record_holds
        tmp="$(mktemp)"
        echo "$name" >"$tmp"
        run_batch "$oracle" "$tmp" "$tree/mutants-out-time"
        python3 "$helper" record "$tree/mutants-out-time/mutants.out/outcomes.json" \
            "$tree/mutants-out-time/mutants.out/log" "$oracle" /dev/stdout /dev/stdout
        rm -rf "$tree/mutants-out-time" "$tmp"
        ;;
    *)
        sed -n '2,/^$/p' "$0" | sed 's/^# \{0,1\}//'
        exit 2
        ;;
esac
