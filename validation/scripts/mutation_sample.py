#!/usr/bin/env python3
"""Helpers of validation/scripts/mutation-testing.sh (docs/mutation-testing.md).

Lives here: the seeded random sample of cargo-mutants' mutants stratified by
file (`sample`), the regular expressions that select one batch of named
mutants (`regexes`), and the conversion of one batch's
`mutants.out/outcomes.json` into the appended results table and the
per-mutant evidence (`record`), and the counts and score line (`score`).

Sampling: the population is cargo-mutants' `--list --json` over the kernel
files. Stratified by file with proportional allocation: file f with N_f of
the N mutants gets round(n·N_f/N) places (largest remainder, ties broken by
file name); within each file the places are drawn without replacement by
Python's `random.Random(seed)`, files visited in sorted order; then the
whole sample is shuffled by the same generator (the order the script runs
it in, so a partly run sample is a uniform random subset of it). One mutant
name a line.
"""

import json
import random
import re
import sys
from collections import defaultdict
from pathlib import Path


def sample(list_json: str, n: int, seed: int, out: str) -> None:
    mutants = json.loads(Path(list_json).read_text())
    by_file = defaultdict(list)
    for m in mutants:
        by_file[m["file"]].append(m["name"])
    total = len(mutants)
    n = min(n, total)
    files = sorted(by_file)
    quotas = {f: n * len(by_file[f]) / total for f in files}
    alloc = {f: int(quotas[f]) for f in files}
    left = n - sum(alloc.values())
    for f in sorted(files, key=lambda f: (-(quotas[f] - alloc[f]), f))[:left]:
        alloc[f] += 1
    rng = random.Random(seed)
    chosen = []
    for f in files:
        chosen.extend(rng.sample(by_file[f], alloc[f]))
    # run order: shuffled too, so that a partly run sample is itself a
    # uniform random subset of the stratified sample
    rng.shuffle(chosen)
    header = [
        f"# stratified sample: {n} of {total} mutants, seed {seed}",
        "# per file (sampled/listed): "
        + ", ".join(f"{f} {alloc[f]}/{len(by_file[f])}" for f in files),
    ]
    Path(out).write_text("\n".join(header + chosen) + "\n")


def names(path: str) -> list:
    lines = Path(path).read_text().splitlines()
    return [l for l in lines if l.strip() and not l.startswith("#")]


def escape(s: str) -> str:
    # the regex crate's meta characters (regex::escape)
    return "".join("\\" + c if c in "\\.+*?()|[]{}^$#&-~" else c for c in s)


def regexes(batch_file: str) -> None:
    for name in names(batch_file):
        print("^" + escape(name) + "$")


def record(outcomes_json: str, log_dir: str, oracle: str, tsv: str, evidence: str) -> None:
    """Appends one line per mutant of a batch to `tsv` (name, file,
    outcome, build s, test s) and what killed it to `evidence`."""
    data = json.loads(Path(outcomes_json).read_text())
    rows, notes = [], []
    for o in data["outcomes"]:
        scen = o["scenario"]
        if not isinstance(scen, dict) or "Mutant" not in scen:
            continue
        m = scen["Mutant"]
        name = m["name"] if "name" in m else describe(m)
        summary = o["summary"]
        times = {p["phase"]: p["duration"] for p in o.get("phase_results", [])}
        outcome = {
            "CaughtMutant": "caught",
            "MissedMutant": "missed",
            "Timeout": "timeout",
            "Unviable": "unviable",
        }.get(summary, summary)
        rows.append(
            "\t".join(
                [
                    name,
                    m["file"],
                    outcome,
                    f"{times.get('Build', 0.0):.1f}",
                    f"{times.get('Test', 0.0):.1f}",
                ]
            )
        )
        log = Path(log_dir) / o["log_path"].split("/")[-1] if o.get("log_path") else None
        if outcome == "caught" and log and log.exists():
            notes.append(f"{name}\t{killers(log.read_text(errors='replace'), oracle)}")
    with open(tsv, "a") as f:
        for r in rows:
            f.write(r + "\n")
    with open(evidence, "a") as f:
        for n in notes:
            f.write(n + "\n")


def describe(m: dict) -> str:
    span = m["span"]["start"]
    return f"{m['file']}:{span['line']}:{span['column']}: {m.get('genre', '')}"


def killers(log: str, oracle: str) -> str:
    """What killed a caught mutant: the failing tests (crate tests) or the
    checks that stopped holding (report checks), or the panic."""
    if oracle == "b":
        stopped = re.findall(r"^([^\s:]+: (?:fails|inconclusive|absent))$", log, re.M)
        if stopped:
            return "; ".join(stopped)
        panic = re.search(r"panicked at [^\n]*\n([^\n]*)", log)
        return "panic: " + (panic.group(1)[:200] if panic else "?")
    failed = re.findall(r"^test (\S+) \.\.\. FAILED$", log, re.M)
    if failed:
        return "; ".join(sorted(set(failed))[:8]) + (" …" if len(set(failed)) > 8 else "")
    return "failed (no test name found: doctest, panic or build of a test target)"


def score(tsv: str, sample_file: str, label: str) -> None:
    want = names(sample_file)
    done = {}
    for line in Path(tsv).read_text().splitlines() if Path(tsv).exists() else []:
        parts = line.split("\t")
        done[parts[0]] = parts[2]
    counts = defaultdict(int)
    for n in want:
        if n in done:
            counts[done[n]] += 1
    viable = counts["caught"] + counts["missed"] + counts["timeout"]
    run = sum(counts.values())
    print(
        f"{label}: run {run} of {len(want)}; viable {viable}, killed {counts['caught']}, "
        f"survived {counts['missed']}, timeout {counts['timeout']}, unviable {counts['unviable']}"
    )
    partial = f" (partial: {run} of {len(want)} run)" if run < len(want) else ""
    print(f"score ({label}): {counts['caught']}/{viable} killed{partial}")


if __name__ == "__main__":
    cmd, *args = sys.argv[1:]
    if cmd == "sample":
        sample(args[0], int(args[1]), int(args[2]), args[3])
    elif cmd == "regexes":
        regexes(args[0])
    elif cmd == "record":
        record(*args)
    elif cmd == "score":
        score(*args)
    elif cmd == "todo":
        # names of the sample not yet in the results table, at most args[2]
        done = set()
        if Path(args[1]).exists():
            done = {l.split("\t")[0] for l in Path(args[1]).read_text().splitlines()}
        todo = [n for n in names(args[0]) if n not in done]
        # nothing at all when every mutant has been run (an empty line
        # would be a batch with no filter: every mutant of the workspace)
        if todo:
            print("\n".join(todo[: int(args[2])]))
    else:
        sys.exit(f"unknown command {cmd}")
