#!/usr/bin/env python3
"""SIGINT in the middle of a large output: interrupt_check.py VKSPLINE TRACK OUT

Starts `vkspline sample TRACK -n 20000 --out OUT` with the default SIGINT disposition (a
shell's background job would ignore it), waits until its temporary file exists and has grown,
sends SIGINT, and checks that the process ends promptly by that signal, that the temporary
file is gone and that OUT is what it was before. Exits 1 on a failure.
"""
import glob
import hashlib
import os
import signal
import subprocess
import sys
import time


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def main():
    vkspline, track, out = sys.argv[1:4]
    before = digest(out)
    folder, name = os.path.split(os.path.abspath(out))
    pattern = os.path.join(folder, "." + name + ".*")
    child = subprocess.Popen(
        [vkspline, "sample", track, "-n", "20000", "--out", out],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 30
    temporary = []
    while time.monotonic() < deadline and child.poll() is None:
        temporary = glob.glob(pattern)
        if temporary and os.path.getsize(temporary[0]) > 1 << 20:
            break
        time.sleep(0.01)
    if child.poll() is not None or not temporary:
        print(f"FAIL: no growing temporary file {pattern} (exit {child.poll()})")
        return 1
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    try:
        child.wait(timeout=5)
    except subprocess.TimeoutExpired:
        child.kill()
        print("FAIL: still running 5 s after SIGINT")
        return 1
    took = time.monotonic() - sent
    errors = []
    if child.returncode != -signal.SIGINT:
        errors.append(f"ended with {child.returncode}, not by SIGINT (status 130 in a shell)")
    if glob.glob(pattern):
        errors.append(f"the temporary file is left: {glob.glob(pattern)}")
    if digest(out) != before:
        errors.append("the previous output was replaced")
    print(f"interrupted after {os.path.getsize(out)} bytes of the old file kept; "
          f"ended {took * 1000:.0f} ms after SIGINT")
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
