#!/usr/bin/python3
"""A hostile user's robot files: mutations of the shipped models and the test scenes, each run
through `simulate --json` on every engine, and each run sorted into a clean run, a clean error
or a failure (the hardening study, repeatable).

  benchmarks/robot_mutations.py [--build DIR] [--files N] [--seed S] [--jobs J]
                                [--seconds T] [--out DIR]

A clean run: exit 0, stdout one JSON object whose every number is finite and whose bodies are
all there, nothing on stderr. A clean error: exit 1 or 2, nothing on stdout, one printable line
on stderr of at most 500 characters starting with "simulate: ". Anything else is a failure: a
signal (an engine's assertion), a sanitizer's report (--build build-asan), an engine's message
on stdout or stderr, a half-written or unparsable JSON, a line that echoes control characters or
runs on, a run that does not end within 60 s. The mutations (seeded, so --seed S gives the same
files): numbers swapped for huge, tiny, negative, NaN and infinite values or scaled; lines
deleted, duplicated and swapped; strings made long, empty or full of control characters; keys
made unknown and long; shapes made degenerate (zero sizes, coincident, collinear and clockwise
vertices); the file truncated, a byte flipped or a NUL put in. Each failure's file is kept in
--out (default runs/robot-mutations) with the command that fails on it; the summary table goes
to stdout and --out/summary.md. Exit 1 when any run failed.
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SOURCES = sorted(
    list((ROOT / "robots" / "models").glob("*.toml"))
    + list((ROOT / "tests" / "data").glob("*.toml"))
    + list((ROOT / "tests" / "fuzz" / "corpus" / "robot").glob("*"))
)
NUMBER = re.compile(r"(?<![\w.\"])[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+)(?![\w.\"])")
STRING = re.compile(r'"(?:[^"\\]|\\.)*"')
SIZE_OR_VERTICES = re.compile(r"^(\s*(?:size|vertices|half_extents)\s*=\s*)(.*)$", re.M)
VALUES = ["1e308", "-1e308", "1e38", "3.5e38", "-3.5e38", "1e154", "1e-300", "1e-8", "1e-45",
          "0", "0.0", "-0.0", "-1", "-1e-8", "nan", "-nan", "inf", "-inf", "+inf", "1e999",
          "9223372036854775807", "-9223372036854775808", "18446744073709551616", "2147483648",
          "4294967296", "1e300", "-1e-300", "5e-324", "360", "1e308 # huge"]
STRINGS = ['"' + "a" * 10000 + '"', '""', '"\\u001b[31mred\\u001b[0m"', '"\\u0007\\u0008\\r\\t"',
           '"\\u0000"', '"' + "\\u00e9" * 500 + '"', '"box"', '"circle"', '"polygon"',
           '"capsule"', '"left_foot"', '"foot"', '"' + "\\u001b]0;title\\u0007" * 50 + '"']
SHAPES = ["[0.0, 0.0]", "[1e-12, 1e-12]", "[0.1]", "[]", "[1e30, 1e30]", "[-0.1, 0.2]",
          "[[0, 0], [0, 0], [0, 0]]", "[[0, 0], [1, 0], [2, 0]]", "[[0, 0], [0, 1], [1, 0]]",
          "[[0, 0], [1, 0]]", "[[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]",
          "[[0, 0], [1, 1], [1, 0], [0, 1]]", "[[1e20, 0], [0, 1e20], [-1e20, 0]]",
          "[" + ", ".join(f"[{math.cos(k / 200 * 6.283):.6f}, {math.sin(k / 200 * 6.283):.6f}]"
                          for k in range(200)) + "]"]


def value_part(line):
    """The span of a `key = value` line's value, comments aside, or None."""
    if "=" not in line or line.lstrip().startswith("#"):
        return None
    start = line.index("=") + 1
    hash_at = line.find("#", start)
    return start, (hash_at if hash_at >= 0 and '"' not in line[hash_at:] else len(line))


def replace_in_value(lines, rng, pattern, make):
    """Replaces one match of `pattern` in some line's value by make(match text)."""
    spots = []
    for i, line in enumerate(lines):
        span = value_part(line)
        if span:
            spots += [(i, m) for m in pattern.finditer(line, *span)]
    if not spots:
        return None
    i, m = rng.choice(spots)
    lines[i] = lines[i][:m.start()] + make(m.group(0)) + lines[i][m.end():]
    return lines


def mutate_number(lines, rng):
    def make(text):
        if rng.random() < 0.5:
            return rng.choice(VALUES)
        factor = rng.choice(["1e6", "-1", "1e-6", "1e20", "-1e20", "10", "0.1", "100", "0.01",
                             "1e3", "1e-3", "2", "0.5"])
        return repr(float(text) * float(factor))
    return replace_in_value(lines, rng, NUMBER, make)


def mutate_lines(lines, rng):
    if not lines:
        return None
    i = rng.randrange(len(lines))
    kind = rng.randrange(4)
    if kind == 0:
        del lines[i]
    elif kind == 1:
        lines.insert(i, lines[i])
    elif kind == 2:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    else:
        lines.insert(i, rng.choice(["[[body]]", "[[joint]]", "[robot]", "[world]", "format = 2",
                                    "[[body]]\nname = \"extra\"", "x = 1", "= 3", "[", "]]"]))
    return lines


def mutate_string(lines, rng):
    return replace_in_value(lines, rng, STRING, lambda _: rng.choice(STRINGS))


def mutate_key(lines, rng):
    keyed = [i for i, l in enumerate(lines) if value_part(l)]
    if not keyed:
        return None
    i = rng.choice(keyed)
    key, rest = lines[i].split("=", 1)
    new = rng.choice(["k" * 3000, "mass_", "\u001b[2Jkey", "name", "shape", "a.b.c", '"quoted key"'])
    lines[i] = (new if rng.random() < 0.8 else key.strip() + "\n" + key.strip()) + " =" + rest
    return lines


def mutate_shape(lines, rng):
    text = "\n".join(lines)
    spots = list(SIZE_OR_VERTICES.finditer(text))
    if not spots:
        return None
    m = rng.choice(spots)
    return (text[:m.start(2)] + rng.choice(SHAPES) + text[m.end(2):]).split("\n")


MUTATIONS = {"number": mutate_number, "line": mutate_lines, "string": mutate_string,
             "key": mutate_key, "shape": mutate_shape}


def mutate_bytes(data, rng):
    kind = rng.randrange(3)
    if kind == 0 or not data:
        return data[:rng.randrange(len(data) + 1)]
    i = rng.randrange(len(data))
    if kind == 1:
        return data[:i] + bytes([data[i] ^ (1 << rng.randrange(8))]) + data[i + 1:]
    return data[:i] + b"\0" + data[i:]


def make_file(index, seed, loadable):
    """The index-th mutated file of the study: (kind, source name, bytes). Most start from a
    file that loads (`loadable`), so that most mutants reach the engines."""
    rng = random.Random(seed * 1_000_003 + index)
    source = rng.choice(loadable if rng.random() < 0.85 else SOURCES)
    data = source.read_bytes()
    kinds = list(MUTATIONS) + ["bytes"]
    count = 1 if rng.random() < 0.7 else rng.randint(2, 4)
    applied = []
    for _ in range(count):
        kind = rng.choice(kinds)
        if kind == "bytes":
            data = mutate_bytes(data, rng)
        else:
            lines = data.decode("utf-8", "replace").split("\n")
            out = MUTATIONS[kind](lines, rng)
            if out is None:
                continue
            data = "\n".join(out).encode("utf-8", "surrogatepass")
        applied.append(kind)
    return "+".join(applied) or "none", source.name, data


def all_finite(value):
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(all_finite(v) for v in value.values())
    if isinstance(value, list):
        return all(all_finite(v) for v in value)
    return True


def judge(rc, out, err):
    """'run', 'error', or the failure's description."""
    if rc < 0:
        return f"signal {-rc}"
    if "Sanitizer" in err or "runtime error:" in err:
        return "sanitizer report"
    if rc == 0:
        if err:
            return "exit 0 with stderr: " + err[:120]
        try:
            result = json.loads(out)
        except ValueError:
            return "exit 0, stdout not one JSON object: " + out[:120]
        if not all_finite(result) or not result.get("bodies"):
            return "exit 0 with a non-finite number or no body"
        return "run"
    if rc not in (1, 2):
        return f"exit {rc}"
    if out:
        return f"exit {rc} with stdout: " + out[:120]
    if not err.endswith("\n") or err.count("\n") != 1:
        return f"exit {rc}, not one line on stderr: " + err[:200]
    line = err[:-1]
    if not line.startswith("simulate: "):
        return "error line without the program's name: " + line[:120]
    if len(line) > 500:
        return f"error line of {len(line)} characters"
    if any(ord(c) < 32 or ord(c) == 127 for c in line):
        return "control character in the error line"
    return "error"


def run_one(simulate, path, backend, seconds, anchoring):
    command = [str(simulate), "--robot", str(path), "--backend", backend, "--seconds",
               str(seconds), "--anchoring", anchoring, "--json"]
    try:
        p = subprocess.run(command, capture_output=True, timeout=60)
    except subprocess.TimeoutExpired:
        return command, "no end within 60 s"
    out = p.stdout.decode("utf-8", "replace")
    err = p.stderr.decode("utf-8", "replace")
    return command, judge(p.returncode, out, err)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default="build", help="build folder (build-asan: sanitizers)")
    parser.add_argument("--files", type=int, default=24744, help="mutated files (default 24744)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=os.cpu_count())
    parser.add_argument("--seconds", type=float, default=1.0, help="simulated seconds a run")
    parser.add_argument("--out", default=str(ROOT / "runs" / "robot-mutations"))
    args = parser.parse_args()
    built = Path(args.build) / "apps" / "simulate"
    if not built.is_file():
        sys.exit(f"robot_mutations: {built}: no such program (build it first)")
    # A copy, so that a rebuild during the study does not pull the program from under it.
    programs = tempfile.TemporaryDirectory()
    simulate = Path(programs.name) / "simulate"
    shutil.copy2(built, simulate)
    backends = subprocess.run([str(simulate), "--list-backends"], capture_output=True, text=True,
                              check=True).stdout.split()
    loadable = [f for f in SOURCES
                if run_one(simulate, f, backends[0], args.seconds, "off")[1] == "run"]
    out = Path(args.out)
    (out / "failures").mkdir(parents=True, exist_ok=True)
    counts = {}  # (kind, backend) -> {"run": n, "error": n, "failed": n}
    failures = []
    with tempfile.TemporaryDirectory() as scratch, \
            concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
        def study(index):
            kind, source, data = make_file(index, args.seed, loadable)
            path = Path(scratch) / f"mutant-{index}.toml"
            path.write_bytes(data)
            anchoring = "on" if index % 4 == 3 else "off"
            results = [(b,) + run_one(simulate, path, b, args.seconds, anchoring) for b in backends]
            path.unlink()
            return index, ("several" if "+" in kind else kind), source, data, results
        done = 0
        for index, kind, source, data, results in pool.map(study, range(args.files)):
            for backend, command, verdict in results:
                cell = counts.setdefault((kind, backend), {"run": 0, "error": 0, "failed": 0})
                if verdict in ("run", "error"):
                    cell[verdict] += 1
                    continue
                cell["failed"] += 1
                kept = out / "failures" / f"mutant-{index}-{source}"
                kept.write_bytes(data)
                failures.append((index, backend, verdict, [str(kept) if c.endswith(".toml") and
                                 "mutant-" in c else c for c in command]))
            done += 1
            if done % 200 == 0 or done == args.files:
                print(f"robot_mutations: {done}/{args.files} files, {len(failures)} failed runs",
                      file=sys.stderr, flush=True)
    write_summary(out, args, backends, counts, failures)
    return 1 if failures else 0


def write_summary(out, args, backends, counts, failures):
    kinds = sorted({k for k, _ in counts})
    lines = [f"# Mutated robot files through simulate --json ({args.files} files, seed {args.seed}, "
             f"{Path(args.build).name}, {args.seconds:g} s a run)", "",
             "| mutation | " + " | ".join(backends) + " |",
             "|---|" + "---|" * len(backends)]
    for kind in kinds:
        cells = []
        for b in backends:
            c = counts.get((kind, b), {"run": 0, "error": 0, "failed": 0})
            cells.append(f"{c['run']} run, {c['error']} error, {c['failed']} failed")
        lines.append(f"| {kind} | " + " | ".join(cells) + " |")
    total = sum(sum(c.values()) for c in counts.values())
    clean = sum(c["run"] + c["error"] for c in counts.values())
    lines += ["", f"Clean runs and clean errors: {clean} of {total} runs "
              f"({100.0 * clean / max(total, 1):.2f}%)."]
    for index, backend, verdict, command in failures[:200]:
        lines.append(f"- file {index} on {backend}: {verdict} (`{' '.join(command)}`)")
    text = "\n".join(lines) + "\n"
    (out / "summary.md").write_text(text)
    print(text)


if __name__ == "__main__":
    sys.exit(main())
