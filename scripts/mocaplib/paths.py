"""Where the scripts find the repository, the shared data and the mocap binary."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
SHARED = (ROOT / ".." / "shared").resolve()  # beside the checkout; not in a fresh clone
DATA = SHARED / "data" / "mocap"
VIDEOS = SHARED / "data" / "video"
MOCAP = ROOT / "build" / "host-release" / "tools" / "mocap"
PRIOR = ROOT / "data" / "prior" / "cmu_pose_prior.bin"  # the shipped learned pose prior
BUNDLED_CLIP = ROOT / "tests" / "fixtures" / "cmu_05_02.bvh"  # in the repository


def require_dir(path: Path, script: str, what: str) -> Path:
    """The folder, or exit with a message saying what is missing and where it was looked for."""
    if not Path(path).is_dir():
        sys.exit(f"{script}: no {what} at {path} (the shared data beside the checkout, "
                 f"{SHARED}; a fresh clone does not have it)")
    return Path(path)


def require_binary(binary: Path | str, script: str) -> str:
    """The mocap binary as a string, or exit saying how to build it."""
    if not Path(binary).is_file():
        sys.exit(f"{script}: no mocap binary at {binary}: build it (cmake --preset host-release "
                 "&& cmake --build build/host-release --target mocap) or pass --binary")
    return str(binary)
