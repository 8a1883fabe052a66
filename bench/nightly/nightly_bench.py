#!/usr/bin/env python3
"""A nightly-scale batch: generates N orders and times `pipegrasp batch` over them cold and warm.

The orders are the paper's three pipes on the ABB IRB 2400 (jobs/pipe1-3.yaml) and Pipe1 on
the KUKA KR 6 R700 and the UR10e (jobs/nightly/), each under three trajectories (the shipped
one, and its carry lifted 20 or 40 mm higher), with seeds 1-7, so contexts repeat under other
ids and seeds as on a real night. Every `--certified-every`-th order is an exhaustive search of
a paper pipe on its shipped trajectory (certified; the contexts repeat too).

    bench/nightly/nightly_bench.py [--orders 60] [--work out/bench-nightly] [--threads 2]
    bench/nightly/nightly_bench.py --generate-only DIR --orders 12   (then: --root DIR, or name DIR jobs)

It runs `batch` three times: cold (empty cache), warm (the cold run's cache, a fresh --out, so
every order is optimised again and answered from the cache where it can be) and resumed (the
warm run's --out again: every order skipped by its input hash), and writes WORK/results.md
with orders per hour, the warm speed-up and the per-order seconds by kind. The per-order fixed
cost (loading the order, robot and cell, building the models) is measured by
`build/bench/order_bench`.
"""

import argparse
import json
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# (name, order file relative to jobs/, may be certified)
BASES = [
    ("pipe1-abb", "pipe1.yaml", True),
    ("pipe2-abb", "pipe2.yaml", True),
    ("pipe3-abb", "pipe3.yaml", True),
    ("pipe1-kuka", "nightly/pipe1-kuka.yaml", False),
    ("pipe1-ur10e", "nightly/pipe1-ur10e.yaml", False),
]
LIFTS_MM = [0, 20, 40]
SEEDS = 7

WAYPOINT = re.compile(r"^(\s*- \{position_mm: \[)([-0-9.]+), ([-0-9.]+), ([-0-9.]+)(\].*)$")


def lifted(text, lift_mm):
    """The order with its carry (every waypoint but the first two and the last two) lifted."""
    lines = text.splitlines(keepends=True)
    waypoints = [i for i, line in enumerate(lines) if WAYPOINT.match(line)]
    for i in waypoints[2:-2]:
        m = WAYPOINT.match(lines[i])
        z = float(m.group(4)) + lift_mm
        lines[i] = f"{m.group(1)}{m.group(2)}, {m.group(3)}, {z:g}{m.group(5)}\n"
    return "".join(lines)


def replace_once(text, old, new):
    if text.count(old) != 1:
        raise SystemExit(f"nightly_bench: expected one '{old}' in a base order")
    return text.replace(old, new)


def generate(directory, count, certified_every):
    """Writes `count` orders into directory/bench/ (robots and cells copied beside them)."""
    jobs = Path(directory)
    if jobs.exists():
        shutil.rmtree(jobs)
    (jobs / "bench").mkdir(parents=True)
    shutil.copytree(ROOT / "jobs" / "robots", jobs / "robots")
    shutil.copytree(ROOT / "jobs" / "cells", jobs / "cells")
    certified_bases = [b for b in BASES if b[2]]
    kinds = []
    for i in range(count):
        certified = certified_every > 0 and i % certified_every == certified_every - 1
        if certified:
            name, file, _ = certified_bases[(i // certified_every) % len(certified_bases)]
            lift = 0
        else:
            name, file, _ = BASES[i % len(BASES)]
            lift = LIFTS_MM[(i // len(BASES)) % len(LIFTS_MM)]
        seed = 1 + i % SEEDS
        text = (ROOT / "jobs" / file).read_text()
        text = re.sub(r"^(robot|cell): (\.\./)?", r"\1: ../", text, flags=re.M)
        order_id = f"o{i:04d}-{name}-lift{lift}-seed{seed}" + ("-certified" if certified else "")
        text = re.sub(r"^id: .*$", f"id: {order_id}", text, count=1, flags=re.M)
        algorithm = "exhaustive" if certified else "bees, strategy: str3"
        text = re.sub(r"^optimiser: \{.*\}$", f"optimiser: {{algorithm: {algorithm}, seed: {seed}}}", text,
                      count=1, flags=re.M)
        text = lifted(text, lift)
        (jobs / "bench" / f"{order_id}.yaml").write_text(text)
        kinds.append("certified" if certified else "heuristic")
    return kinds


def child_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_batch(pipegrasp, jobs, out, cache, threads):
    """Runs the batch; returns its wall seconds, CPU seconds (all threads) and summary."""
    cpu_before = child_cpu_seconds()
    started = time.monotonic()
    result = subprocess.run([pipegrasp, "batch", str(jobs / "bench"), "--out", str(out), "--cache", str(cache),
                             "--threads", str(threads)], capture_output=True, text=True)
    seconds = time.monotonic() - started
    cpu = child_cpu_seconds() - cpu_before
    if result.returncode != 0:
        sys.stderr.write(result.stderr)
        raise SystemExit(f"nightly_bench: batch exited with {result.returncode}")
    return seconds, cpu, json.loads((out / "summary.json").read_text())


def median(values):
    values = sorted(values)
    n = len(values)
    if n == 0:
        return float("nan")
    return values[n // 2] if n % 2 else (values[n // 2 - 1] + values[n // 2]) / 2


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--orders", type=int, default=60)
    parser.add_argument("--certified-every", type=int, default=10, help="every K-th order is exhaustive (0: none)")
    parser.add_argument("--work", default="out/bench-nightly")
    parser.add_argument("--pipegrasp", default=str(ROOT / "build" / "pipegrasp"))
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--generate-only", metavar="DIR", help="only write the orders into DIR/bench/")
    args = parser.parse_args()

    if args.generate_only:
        kinds = generate(args.generate_only, args.orders, args.certified_every)
        print(f"{len(kinds)} orders ({kinds.count('certified')} certified) in {args.generate_only}/bench")
        return

    work = Path(args.work).resolve()
    jobs = work / "jobs"
    kinds = generate(jobs, args.orders, args.certified_every)
    for name in ("cold", "warm", "cache"):
        shutil.rmtree(work / name, ignore_errors=True)
    cache = work / "cache" / "bench.sqlite"
    runs = {}
    load_before = os.getloadavg()[0]
    runs["cold"] = run_batch(args.pipegrasp, jobs, work / "cold", cache, args.threads)
    runs["warm"] = run_batch(args.pipegrasp, jobs, work / "warm", cache, args.threads)
    runs["resumed"] = run_batch(args.pipegrasp, jobs, work / "warm", cache, args.threads)

    n = len(kinds)
    lines = [
        "# Nightly-scale batch",
        "",
        f"{n} orders ({kinds.count('certified')} certified: exhaustive), `--threads {args.threads}`, "
        f"{os.cpu_count()} cores, {platform.processor() or platform.machine()}, "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average before "
        f"{load_before:.1f} (other processes share the cores: CPU seconds do not depend on them).",
        f"Command: `bench/nightly/nightly_bench.py --orders {args.orders} --certified-every {args.certified_every} "
        f"--threads {args.threads}`",
        "",
        "| run | wall s | CPU s | orders/hour | orders/hour of 2 cores' CPU | median s per order: heuristic | certified | status |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |",
    ]
    for name, (seconds, cpu, summary) in runs.items():
        per_kind = {k: [r["seconds"] for r, kind in zip(summary["rows"], kinds) if kind == k]
                    for k in ("heuristic", "certified")}
        lines.append(f"| {name} | {seconds:.1f} | {cpu:.1f} | {n * 3600 / seconds:,.0f} | {n * 3600 * 2 / cpu:,.0f} | "
                     f"{median(per_kind['heuristic']):.3f} | "
                     f"{median(per_kind['certified']):.3f} | {summary['outcome']} |")
    (cold, cold_cpu, _), (warm, warm_cpu, _) = runs["cold"], runs["warm"]
    lines += ["", f"Warm is {cold / warm:.1f}x faster than cold in wall time, {cold_cpu / warm_cpu:.1f}x in CPU time."]
    # Same results warm and cold: the rows without what may differ.
    volatile = {"seconds", "cache_hits", "skipped"}
    strip = lambda rows: [{k: v for k, v in r.items() if k not in volatile} for r in rows]
    same = strip(runs["cold"][2]["rows"]) == strip(runs["warm"][2]["rows"])
    lines.append(f"Cold and warm rows equal (apart from seconds and cache hits): {'yes' if same else 'NO'}.")
    text = "\n".join(lines) + "\n"
    (work / "results.md").write_text(text)
    print(text, end="")
    if not same:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
