"""Running `mocap` jobs: one at a time or in parallel, with progress on stderr, and a failure that
names the command line.

run() / run_json() raise RunFailed when a command cannot start, times out, exits non-zero or
(run_json) prints no JSON; try_json() gives {"error": ...} instead, for tables that show a
failed run as a cell. parallel() maps a function over items on worker threads; run_all() runs
{key: argv} that way. entry() turns a RunFailed into a one-line message and exit status 1.
"""
from __future__ import annotations

import concurrent.futures
import json
import shlex
import shutil
import subprocess
import sys
import threading
import time
from typing import Callable, Iterable


def command_line(argv: Iterable) -> str:
    return shlex.join(str(a) for a in argv)


class RunFailed(Exception):
    """A command that failed: why (e.g. "exit status 1: <stderr's last lines>") and its stderr."""

    def __init__(self, argv: list, why: str, stderr: str = ""):
        super().__init__(f"{command_line(argv)}: {why}")
        self.argv, self.why, self.stderr = list(argv), why, stderr


def run(argv: list, timeout: float | None = None) -> str:
    """The command's stdout; RunFailed if it could not start, timed out or exited non-zero."""
    argv = [str(a) for a in argv]
    try:
        p = subprocess.run(argv, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise RunFailed(argv, f"timed out after {timeout:g} s") from None
    except OSError as e:
        raise RunFailed(argv, f"could not start: {e}") from None
    if p.returncode != 0:
        tail = " ".join(p.stderr.strip().splitlines()[-3:])[-400:]
        what = (f"killed by signal {-p.returncode}" if p.returncode < 0
                else f"exit status {p.returncode}")
        raise RunFailed(argv, f"{what}: {tail or '(no stderr)'}", p.stderr)
    return p.stdout


def run_json(argv: list, timeout: float | None = None):
    """The command's stdout parsed as JSON; RunFailed as run(), or if it is not JSON."""
    out = run(argv, timeout)
    try:
        return json.loads(out)
    except ValueError as e:
        raise RunFailed(argv, f"output is not JSON ({e})") from None


def try_json(argv: list, timeout: float | None = None) -> dict:
    """run_json(), or {"error": the command's stderr (or why it failed)}."""
    try:
        return run_json(argv, timeout)
    except RunFailed as e:
        return {"error": e.stderr.strip() or e.why}


class Progress:
    """"[done/total] ... elapsed | what" on stderr: rewritten in place on a terminal, a line every
    10 s otherwise. A failure gets a line of its own."""

    def __init__(self, total: int, show_cached: bool = False):
        self.total, self.done, self.failed, self.cached = total, 0, 0, 0
        self.show_cached = show_cached
        self.start = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.lock = threading.Lock()
        self.last_print = 0.0

    def update(self, what: str = "", ok: bool = True, cached: bool = False,
               failure: str = "") -> None:
        with self.lock:
            self.done += 1
            self.failed += not ok
            self.cached += cached
            el = time.monotonic() - self.start
            line = (f"[{self.done}/{self.total}] {self.failed} failed, " +
                    (f"{self.cached} cached, " if self.show_cached else "") +
                    f"{int(el // 60)}:{int(el % 60):02d} elapsed" + (f" | {what}" if what else ""))
            if not ok and failure:
                sys.stderr.write(("\r\033[K" if self.tty else "") + f"FAILED: {failure}\n")
            if self.tty:
                sys.stderr.write("\r\033[K" + line[:shutil.get_terminal_size().columns - 1])
                if self.done == self.total:
                    sys.stderr.write("\n")
            elif self.done == self.total or time.monotonic() - self.last_print > 10:
                sys.stderr.write(line + "\n")
                self.last_print = time.monotonic()
            sys.stderr.flush()


def parallel(fn: Callable, items: list, workers: int,
             report: Callable | None = None, progress: bool = True) -> list:
    """[fn(item) for item in items] on `workers` threads, in the items' order. report(item,
    result) is called as each finishes (default: a Progress line). The first exception cancels
    the items not yet started and is raised once the running ones end."""
    items = list(items)
    if report is None and progress and items:
        bar = Progress(len(items))

        def report(item, result):
            bar.update()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        futures = {pool.submit(fn, item): i for i, item in enumerate(items)}
        try:
            for fut in concurrent.futures.as_completed(futures):
                result = fut.result()
                if report:
                    report(items[futures[fut]], result)
        except BaseException:
            for f in futures:
                f.cancel()
            raise
        return [f.result() for f in futures]


def run_all(jobs: dict, workers: int, timeout: float | None = None,
            keep_failures: bool = False, progress: bool = True) -> dict:
    """{key: argv} run in parallel: {key: the JSON each printed}. A failure raises RunFailed, or
    with keep_failures gives {"error": ...} for its key (see try_json)."""
    keys = list(jobs)
    one = try_json if keep_failures else run_json
    results = parallel(lambda k: one(jobs[k], timeout), keys, workers, progress=progress)
    return dict(zip(keys, results))


def entry(main: Callable[[], int | None], script: str) -> int:
    """main()'s exit status; a RunFailed becomes "script: command: why" on stderr and status 1."""
    try:
        return main() or 0
    except RunFailed as e:
        sys.stderr.write(("\r\033[K" if sys.stderr.isatty() else "") + f"{script}: {e}\n")
        return 1
