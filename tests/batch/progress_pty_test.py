#!/usr/bin/env python3
"""`pipegrasp batch --jobs 2` on a pseudo-terminal 80 columns wide, and on a pipe.

On the terminal: no line of the output reaches the 80th column (so nothing wraps and the block
redraws in place), both running orders are named in one frame, every order keeps its line, and
the warning about the cache stays in the output. On a pipe: plain lines, no control codes.
Usage: progress_pty_test.py PIPEGRASP SOURCE_DIR
"""
import fcntl
import os
import re
import shutil
import sqlite3
import struct
import subprocess
import sys
import tempfile
import termios


def coarse_order(source, order_id):
    with open(os.path.join(source, "jobs", "pipe1.yaml")) as f:
        text = f.read()
    text = text.replace("grid: {len_step_mm: 1, phi_step_deg: 1}", "grid: {len_step_mm: 25, phi_step_deg: 15}")
    text = text.replace("optimiser: {algorithm: bees, strategy: str3, seed: 1}",
                        "optimiser: {algorithm: bees, strategy: str3, seed: 1, max_iterations: 30}")
    return re.sub(r"^id: .*$", "id: " + order_id, text, count=1, flags=re.M)


def run_on_terminal(args, cwd):
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    env = dict(os.environ)
    env.pop("COLUMNS", None)
    # stdout (the summary's one line) to a pipe: the terminal shows stderr, the progress.
    child = subprocess.Popen(args, cwd=cwd, stdin=slave, stdout=subprocess.DEVNULL, stderr=slave, env=env)
    os.close(slave)
    output = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: the child closed the terminal
            break
        if not chunk:
            break
        output += chunk
    os.close(master)
    return child.wait(), output.decode("utf-8")


def main():
    binary, source = sys.argv[1], sys.argv[2]
    work = tempfile.mkdtemp(prefix="pipegrasp-progress-pty-")
    failures = []
    try:
        jobs = os.path.join(work, "jobs")
        for part in ("robots", "cells"):
            shutil.copytree(os.path.join(source, "jobs", part), os.path.join(jobs, part))
        files = []
        for k in range(3):
            name = "an-order-whose-file-name-is-long-enough-to-need-cutting-on-eighty-columns-%d.yaml" % k
            with open(os.path.join(jobs, name), "w") as f:
                f.write(coarse_order(source, "pty-%d" % k))
            files.append(name)
        # A cache of a newer pipegrasp: a warning on stderr, and the batch goes on without it.
        cache = os.path.join(work, "newer.sqlite")
        sqlite3.connect(cache).execute("PRAGMA user_version = 999").connection.close()

        status, out = run_on_terminal([binary, "batch", "jobs", "--out", "out", "--jobs", "2", "--threads", "2",
                                       "--cache", cache], work)
        if status != 0:
            failures.append("batch exited with %d:\n%s" % (status, out))
        # Every stretch of text starts in the first column (after \r, \n or the block's erase).
        for run in re.split(r"\r|\n|\x1b\[[0-9]*[AJK]", out):
            if len(run) > 79:
                failures.append("a line reaches the 80th column: %r" % run)
        if not re.search(r"\x1b\[[0-9]*A", out):
            failures.append("the block was never redrawn in place")
        # A frame: what is drawn after the block's erase, up to the next cursor movement.
        frames = [re.split(r"\r(?!\n)|\x1b\[", frame, maxsplit=1)[0] for frame in out.split("\x1b[J")[1:]]
        if not any(re.search(r"-0\.yaml \(\d+ evaluations\)\r\n.*-1\.yaml \(\d+ evaluations\)", frame)
                   for frame in frames):
            failures.append("no frame names both running orders:\n%r" % frames)
        flat = out.replace("\r\n", "")
        if "newer" not in flat or "going on without the cache" not in flat:
            failures.append("the cache warning is missing:\n%s" % out)
        for k, name in enumerate(files):
            if not re.search(r"\[[123]/3\] " + re.escape(name) + r": ok S", flat):
                failures.append("no finished line for %s:\n%r" % (name, flat))
        final = out.rstrip("\r\n").rsplit("\n", 1)[-1]
        if not final.lstrip("\r").startswith("[####################] 3/3"):
            failures.append("the last line is not the final bar: %r" % final)

        # On a pipe: the same orders (skipped as unchanged now), plain lines only.
        piped = subprocess.run([binary, "batch", "jobs", "--out", "out", "--jobs", "2", "--cache", "off"], cwd=work,
                               stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if "\x1b" in piped.stderr or "\r" in piped.stderr:
            failures.append("control codes on a pipe: %r" % piped.stderr)
        if len(re.findall(r"^\[[123]/3\] .*: ok", piped.stderr, flags=re.M)) != 3:
            failures.append("not one line per order on a pipe:\n%s" % piped.stderr)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for failure in failures:
        print("FAILED:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
