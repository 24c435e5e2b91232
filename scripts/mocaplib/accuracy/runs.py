"""Running the accuracy report's jobs: each from the cache when the same binary ran it on the same
clip, else through the shared runner (then cached); a run that fails or lacks a key the tables
need is an Outcome with its error, never cached."""
from __future__ import annotations

import datetime
import time
from dataclasses import dataclass
from pathlib import Path

from mocaplib import runner
from mocaplib.accuracy.jobs import BASELINES_NONE, BASELINES_TRUTH, REQUIRED, Job
from mocaplib.cache import ResultCache, file_stamp


@dataclass
class Outcome:
    job: Job
    ok: bool
    result: dict | None = None
    error: str = ""
    cached: bool = False
    wall_s: float = 0.0
    binary_sha: str = ""


def validate(job: Job, r: object) -> str:
    """What the run's JSON lacks for the tables ("" if nothing)."""
    if not isinstance(r, dict):
        return "output is not a JSON object"
    missing = [k for k in REQUIRED if k not in r]
    if job.baselines:
        b = r.get("baselines")
        if not isinstance(b, dict):
            missing.append("baselines")
        else:
            want = ("batch",) + (BASELINES_TRUTH if job.cond.init == "truth" else BASELINES_NONE)
            missing += [f"baselines.{k}" for k in want if not isinstance(b.get(k), dict)]
    return f"missing keys: {', '.join(missing)}" if missing else ""


def identity(job: Job, digest: str) -> dict:
    """What a cached result of the job must match: arguments, clip, clip file and binary."""
    return {"clip": job.rel, "clip_stamp": file_stamp(job.clip.path), "args": job.record_args(),
            "binary_sha256": digest}


def load_cached(cache: ResultCache, job: Job, digest: str) -> Outcome | None:
    """A cached result of the same run by the same mocap binary, or None."""
    rec = cache.load(job.key(), identity(job, digest))
    if rec is None or validate(job, rec.get("result")):
        return None
    return Outcome(job, True, rec["result"], cached=True, wall_s=rec.get("wall_s", 0.0),
                   binary_sha=rec.get("binary_sha256", ""))


def run_job(job: Job, binary: Path, digest: str, cache: ResultCache, timeout: float,
            commit: str) -> Outcome:
    start = time.monotonic()
    try:
        r = runner.run_json([binary] + job.args(), timeout)
    except runner.RunFailed as e:
        return Outcome(job, False, error=e.why, wall_s=time.monotonic() - start)
    wall = time.monotonic() - start
    problem = validate(job, r)
    if problem:
        return Outcome(job, False, error=problem, wall_s=wall)
    cache.store(job.key(), identity(job, digest),
                {"git_commit": commit, "wall_s": wall,
                 "finished_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(
                     timespec="seconds"),
                 "result": r})
    return Outcome(job, True, r, wall_s=wall, binary_sha=digest)


def run_jobs(jobs: list[Job], binary: Path, digest: str, cache: ResultCache, timeout: float,
             commit: str, workers: int, fresh: bool) -> list[Outcome]:
    """Every job's Outcome: cached ones first (unless fresh), the rest run longest first."""
    progress = runner.Progress(len(jobs), show_cached=True)

    def report(job: Job, o: Outcome) -> None:
        progress.update(f"{job.rel} {job.body} {job.cost} {job.cond.label}", o.ok, o.cached,
                        f"{job.describe()}: {o.error}")

    outcomes: list[Outcome] = []
    todo = []
    for job in jobs:
        o = None if fresh else load_cached(cache, job, digest)
        if o is not None:
            outcomes.append(o)
            report(job, o)
        else:
            todo.append(job)
    todo.sort(key=lambda j: -j.cost_estimate())  # keeps the workers busy to the end
    outcomes += runner.parallel(lambda j: run_job(j, binary, digest, cache, timeout, commit),
                                todo, workers, report)
    return outcomes
