"""The motion-capture clips the evaluations use, and their roles.

Under DATA (../shared/data/mocap): the learned pose prior and the pose network's joint offsets are
learned on cmu_more/ (55 CMU clips, free for commercial use); the ten clips of bandai_namco/ and
cmu_creativeinquiry/ are held out, and every figure the docs call "held out" is on them. Dance
is what matters for the box: HELD_OUT_DANCE and CMU subject 5's modern dance in cmu_more/.

Weights are chosen on cmu_more/ alone, split by subject: fold A is subject 5 (the 05_* dance
clips), fold B the other subjects. A prior trained on one fold scores clips of the other
(FOLD_TESTS), so no clip is scored by a prior that saw it.
"""
from __future__ import annotations

import sys
from pathlib import Path

from mocaplib.paths import DATA

HELD_OUT_DIRS = ("bandai_namco", "cmu_creativeinquiry")
HELD_OUT_COUNT = 10
BANDAI_DIR = "bandai_namco"  # CC BY-NC 4.0: evaluation only
TRAINING_DIR = "cmu_more"
# The held-out dance: Bandai-Namco's dance and CMU's modern dance and pirouette.
HELD_OUT_DANCE = ("bandai_namco/dataset-1_dance-short_normal_001.bvh",
                  "cmu_creativeinquiry/05_20_modern_dance_mb.bvh",
                  "cmu_creativeinquiry/pirouette_threejs.bvh")
FOLD_A_PREFIX = "05_"  # CMU subject 5: fold A
TRAINING_DANCE_GLOB = FOLD_A_PREFIX + "*.bvh"  # subject 5's modern dance

FOLD_A_PRIOR = "trained_on_A.bin"
FOLD_B_PRIOR = "trained_on_B.bin"
# Clips of cmu_more/ scored in the fold split, with the fold prior that did not see them.
FOLD_A_TESTS = ("05_02", "05_06", "05_10", "05_13", "05_18")  # scored by the prior trained on B
FOLD_B_TESTS = ("60_03", "61_12", "131_02", "13_29", "06_10")  # scored by the prior trained on A


def held_out(data: Path = DATA) -> list[Path]:
    """The ten held-out clips, sorted."""
    return sorted(p for d in HELD_OUT_DIRS for p in (Path(data) / d).glob("*.bvh"))


def require_held_out(script: str, data: Path = DATA) -> list[Path]:
    """The ten held-out clips, or exit saying where they were looked for."""
    clips = held_out(data)
    if len(clips) != HELD_OUT_COUNT:
        sys.exit(f"{script}: expected the {HELD_OUT_COUNT} held-out clips under "
                 f"{data}/{{{','.join(HELD_OUT_DIRS)}}}, found {len(clips)} (the shared data "
                 "beside the checkout; a fresh clone does not have it)")
    return clips


def held_out_dance(data: Path = DATA) -> list[Path]:
    return [Path(data) / c for c in HELD_OUT_DANCE]


def training(glob: str = "*.bvh", data: Path = DATA) -> list[Path]:
    """Clips of cmu_more/ matching glob, sorted."""
    return sorted((Path(data) / TRAINING_DIR).glob(glob))


def is_held_out(clip: Path) -> bool:
    return any(part in HELD_OUT_DIRS for part in Path(clip).parts)


def in_fold_a(clip: Path) -> bool:
    return Path(clip).name.startswith(FOLD_A_PREFIX)


def folds(data: Path = DATA) -> tuple[tuple[str, list[Path]], tuple[str, list[Path]]]:
    """(prior file name, the clips it is trained on) for fold A and fold B."""
    clips = training(data=data)
    return ((FOLD_A_PRIOR, [c for c in clips if in_fold_a(c)]),
            (FOLD_B_PRIOR, [c for c in clips if not in_fold_a(c)]))


def unseen_fold_prior(clip: Path) -> str:
    """The fold prior that was not trained on this cmu_more/ clip."""
    return FOLD_B_PRIOR if in_fold_a(clip) else FOLD_A_PRIOR


def fold_tests(per_fold: int = 5, data: Path = DATA) -> list[tuple[Path, str]]:
    """(clip, the fold prior that did not see it): per_fold clips of fold A, then of fold B."""
    return ([(Path(data) / TRAINING_DIR / f"{c}.bvh", FOLD_B_PRIOR)
             for c in FOLD_A_TESTS[:per_fold]] +
            [(Path(data) / TRAINING_DIR / f"{c}.bvh", FOLD_A_PRIOR)
             for c in FOLD_B_TESTS[:per_fold]])
