"""Test support for the runners' test_convert.py: a stand-in for an algorithm's program (a shell
script writing what the real one writes) and a runner stopped the way the signal ladder stops
it (SIGTERM once the stand-in has written its files). Standard library only."""

from __future__ import annotations

import os
import signal
import subprocess
import time


def write_stand_in(path: str, body: str, ready: str | None = None) -> str:
    """An executable /bin/sh script running `body`; with `ready`, it then creates that file and
    waits (exec sleep: the forwarded SIGTERM ends it, as it ends a real program)."""
    text = "#!/bin/sh\nset -e\n" + body.rstrip("\n") + "\n"
    if ready is not None:
        text += f": > '{ready}'\nexec sleep 120\n"
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    os.chmod(path, 0o755)
    return path


def run_and_stop(argv, ready: str, env=None, cwd=None, limit_s: float = 60.0):
    """Start a runner (argv), wait until its stand-in has created `ready`, send the runner SIGTERM
    and return (its exit status, its output). Fails (AssertionError) when the runner ends first
    or the stand-in is not ready within limit_s (a bound against a hang, not a timing check)."""
    p = subprocess.Popen(argv, env=env, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + limit_s
    while not os.path.exists(ready):
        if p.poll() is not None or time.monotonic() > deadline:
            p.kill()
            out = p.communicate()[0]
            raise AssertionError(f"the stand-in never got ready (status {p.returncode}): {out}")
        time.sleep(0.02)
    p.send_signal(signal.SIGTERM)
    try:
        out = p.communicate(timeout=limit_s)[0]
    except subprocess.TimeoutExpired:
        p.kill()
        out = p.communicate()[0]
        raise AssertionError(f"the runner did not end after SIGTERM: {out}")
    return p.returncode, out
