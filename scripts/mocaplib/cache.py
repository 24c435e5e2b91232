"""Results of runs kept on disk, and the snapshot of the binary that made them.

A ResultCache holds one JSON record per key (a relative path): the run's identity (what the
result depends on: its arguments, the input's size and time, the binary's hash) and the result.
load() gives a record only if its identity matches; store() writes one atomically, so parallel
runs and an interrupted run never leave half a file.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with Path(path).open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def file_stamp(path: Path) -> list[int]:
    """[size, mtime ns]: what a cached result of the file is checked against."""
    st = Path(path).stat()
    return [st.st_size, st.st_mtime_ns]


def snapshot_binary(binary: Path, folder: Path, script: str) -> tuple[Path, str]:
    """(copy, sha256) of the mocap binary in folder/bin/, taken once its size and time are stable
    and it runs, so a rebuild during a long run cannot break it; exits if it cannot be used."""
    last_error = ""
    for _ in range(60):
        try:
            st1 = binary.stat()
            time.sleep(1.0)
            st2 = binary.stat()
            if (st1.st_size, st1.st_mtime_ns) != (st2.st_size, st2.st_mtime_ns):
                last_error = "binary is changing (being rebuilt?)"
                continue
            digest = sha256(binary)
            dest = folder / "bin" / f"mocap-{digest[:16]}"
            if not dest.exists():
                dest.parent.mkdir(parents=True, exist_ok=True)
                tmp = dest.with_suffix(".tmp")
                shutil.copy2(binary, tmp)
                if sha256(tmp) != digest:
                    last_error = "binary changed while being copied"
                    tmp.unlink()
                    continue
                tmp.rename(dest)
            probe = subprocess.run([str(dest), "eval", "--help"], capture_output=True, timeout=30)
            if probe.returncode != 0:
                last_error = f"`mocap eval --help` exited {probe.returncode}"
                continue
            return dest, digest
        except (OSError, subprocess.SubprocessError) as e:
            last_error = str(e)
            time.sleep(2.0)
    sys.exit(f"{script}: cannot use the mocap binary {binary}: {last_error}")


class ResultCache:
    def __init__(self, folder: Path):
        self.folder = Path(folder)

    def load(self, key: str, identity: dict) -> dict | None:
        """The record stored under key if every identity field matches, else None."""
        try:
            rec = json.loads((self.folder / key).read_text())
        except (OSError, ValueError):
            return None
        if not isinstance(rec, dict) or any(rec.get(k) != v for k, v in identity.items()):
            return None
        return rec

    def store(self, key: str, identity: dict, record: dict) -> None:
        path = self.folder / key
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + f".tmp{os.getpid()}-{threading.get_ident()}")
        tmp.write_text(json.dumps({**identity, **record}, indent=1))
        tmp.replace(path)
