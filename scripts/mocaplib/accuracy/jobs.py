"""The accuracy report's job model: the clips, the conditions, one `mocap eval` run per Job, and
which runs the report needs (its tables' and the ablation's)."""
from __future__ import annotations

import fnmatch
import hashlib
import re
import shlex
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from mocaplib import clips as clip_roles

BODIES = ("upper", "full")
COSTS = ("depth_change", "velocity", "angular", "hmm")
BASELINE_COST = "velocity"  # the run whose baselines are reported (they do not depend on the cost)

# What every run's JSON must hold, and the baselines of a run that asks for them.
METRICS = ("flip_accuracy", "flip_accuracy_decided", "mpjpe_mm", "pa_mpjpe_mm", "mpjve_mm")
REQUIRED = ("frames", "flip_accuracy", "flip_accuracy_decided", "flip_undecided_share", "mpjpe_mm",
            "pa_mpjpe_mm", "mpjve_mm", "decode_us_per_frame")
BASELINES_TRUTH = ("per_frame", "toward_camera", "keep_first", "keep_first_continuous",
                   "true_signs", "true_signs_continuous")
BASELINES_NONE = ("per_frame", "toward_camera", "true_signs", "true_signs_continuous")


@dataclass(frozen=True)
class Condition:
    label: str
    noise: float
    yaw: float
    lag: int
    init: str = "truth"


DEFAULT = Condition("default (noise 1, yaw 0, lag 10)", 1, 0, 10)
CONDITIONS = (
    Condition("noise 0", 0, 0, 10),
    DEFAULT,
    Condition("noise 2", 2, 0, 10),
    Condition("yaw 30", 1, 30, 10),
    Condition("yaw 60", 1, 60, 10),
    Condition("lag 5", 1, 0, 5),
    Condition("lag 30", 1, 0, 30),
)
INIT_NONE = Condition("default, init none", 1, 0, 10, "none")
ALL_CONDITIONS = CONDITIONS + (INIT_NONE,)

# The ablation (section 3): each idea switched on alone on top of the paper's decoder (velocity
# cost, joint limits and collisions, the clamp), then all together. Prior/anatomy variants are
# added when the mocap binary has those options (see ablation_variants()).
ABLATION_CONDITIONS = tuple(
    Condition(f"{lbl}, init {init}", n, y, 10, init)
    for init in ("none", "truth")
    for lbl, n, y in (("noise 0", 0, 0), ("noise 1", 1, 0), ("noise 2", 2, 0),
                      ("yaw 30", 1, 30), ("yaw 60", 1, 60)))
BASE_VARIANT = ("paper's decoder (velocity, constraints, clamp)", ("--depth", "clamp"))


def num(x: float) -> str:
    """A number for the command line: 1.0 -> '1', 2.5 -> '2.5'."""
    return str(int(x)) if float(x).is_integer() else repr(float(x))


@dataclass
class Clip:
    path: Path
    rel: str  # relative to the data dir, with '/'
    group: str  # first folder under the data dir ('' at the top)
    source_frames: int | None = None
    source_fps: float | None = None

    @property
    def name(self) -> str:
        return self.path.name

    @property
    def bandai(self) -> bool:
        return self.group == clip_roles.BANDAI_DIR

    @property
    def held_out(self) -> bool:
        return self.group in clip_roles.HELD_OUT_DIRS


def read_bvh_header(path: Path) -> tuple[int | None, float | None]:
    frames = fps = None
    try:
        with path.open("r", errors="replace") as f:
            for line in f:
                s = line.strip()
                if s.startswith("Frames:"):
                    frames = int(s.split(":", 1)[1])
                elif s.startswith("Frame Time:"):
                    t = float(s.split(":", 1)[1])
                    fps = 1.0 / t if t > 0 else None
                    break
    except (OSError, ValueError):
        pass
    return frames, fps


def find_clips(data: Path, patterns: list[str] | None, quick: bool) -> list[Clip]:
    """Every *.bvh under data (recursively, sorted); with quick the held-out ones only; with
    patterns those whose name or path under data matches one."""
    clips = []
    for p in sorted(data.rglob("*.bvh"), key=lambda p: p.relative_to(data).as_posix()):
        if not p.is_file():
            continue
        rel = p.relative_to(data).as_posix()
        group = rel.split("/", 1)[0] if "/" in rel else ""
        if quick and group not in clip_roles.HELD_OUT_DIRS:
            continue
        if patterns and not any(fnmatch.fnmatch(p.name, g) or fnmatch.fnmatch(rel, g)
                                for g in patterns):
            continue
        frames, fps = read_bvh_header(p)
        clips.append(Clip(p, rel, group, frames, fps))
    return clips


@dataclass(frozen=True)
class Job:
    clip: Clip = field(hash=False, compare=False)
    rel: str
    body: str
    cost: str
    cond: Condition
    baselines: bool
    extra: tuple = ()  # ablation variant: extra `mocap eval` arguments

    def args(self) -> list[str]:
        a = ["eval", "--paper", "--bvh", str(self.clip.path), "--body", self.body, "--noise",
             num(self.cond.noise), "--yaw", num(self.cond.yaw), "--lag", str(self.cond.lag),
             "--init", self.cond.init]
        if "--cost" not in self.extra:  # a variant may choose another cost
            a += ["--cost", self.cost]
        if not self.baselines:
            a.append("--no-baselines")
        return a + list(self.extra) + ["--json"]

    def record_args(self) -> list[str]:
        """The arguments as cached: the clip by its path under the data dir."""
        return [self.rel if a == str(self.clip.path) else a for a in self.args()]

    def key(self) -> str:
        c = self.cond
        stem = re.sub(r"[^A-Za-z0-9._-]+", "_", self.rel.removesuffix(".bvh").replace("/", "__"))
        tail = (f"{self.body}-{self.cost}-n{num(c.noise)}-y{num(c.yaw)}-l{c.lag}-{c.init}"
                f"{'' if self.baselines else '-nobase'}")
        if self.extra:
            slug = re.sub(r"[^A-Za-z0-9._-]+", "_", "_".join(self.extra))
            tail += "-x" + (slug if len(slug) < 60 else hashlib.sha256(slug.encode()).hexdigest()[:16])
        return f"{stem}/{tail}.json"

    def describe(self) -> str:
        return " ".join(shlex.quote(a) for a in ["mocap"] + self.record_args())

    def cost_estimate(self) -> float:
        """Relative run time, to start the longest first (full body, big files, init none)."""
        return (self.clip.path.stat().st_size / (self.clip.source_fps or 30) *
                (4 if self.body == "full" else 1) *
                (2 if self.cond.init == "none" or self.baselines else 1))


def ablation_variants(binary: Path, prior: Path | None) -> list[tuple[str, tuple]]:
    """(label, extra args) of the ablation rows, the base first and "all" last."""
    try:
        help_text = subprocess.run([str(binary), "eval", "--help"], capture_output=True,
                                   text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        help_text = ""
    # The decoder re-acquires signs by default (DecoderConfig::reacquire_nats); the rows that
    # switch one idea on top of the paper's decoder switch it off.
    paper = ("--reacquire", "inf") if "--reacquire" in help_text else ()
    clamp = ("--depth", "clamp") + paper
    rows = [(BASE_VARIANT[0], clamp)]
    rows += [(f"cost {c} (instead of velocity)", clamp + ("--cost", c))
             for c in ("depth_change", "angular", "hmm")]
    rows += [("no joint limits, no collisions", clamp + ("--no-limits", "--no-collisions")),
             ("+ continuous depth", paper),
             ("+ occlusion evidence (simulated, exact)", clamp + ("--evidence", "occlusion")),
             ("+ occlusion evidence, 20% reversed", clamp + ("--evidence", "occlusion",
                                                           "--evidence-error", "0.2"))]
    if paper:
        rows.append(("+ re-acquisition (1024 nats)", ("--depth", "clamp")))
    everything = ("--evidence", "occlusion")
    if prior is not None and "--prior" in help_text:
        rows.append(("+ learned pose prior", clamp + ("--prior", str(prior))))
        if "--no-prior-adapt" in help_text:  # differs from the row above with init truth only
            rows.append(("+ learned pose prior, not adapted to the first pose",
                         clamp + ("--prior", str(prior), "--no-prior-adapt")))
        everything += ("--prior", str(prior))
    if "--anatomy" in help_text:
        rows.append(("+ anatomical priors", clamp + ("--anatomy",)))
        everything += ("--anatomy",)
    if "scale" in help_text:
        # Not in the box: the tracker gives no scale cues yet (docs/RECONSTRUCTION.md).
        rows.append(("+ scale evidence (simulated: 3 m, 5% size error)",
                     clamp + ("--evidence", "scale")))
        rows.append(("all together and scale evidence (not in the box)",
                     everything + ("--evidence", "scale")))
    if "--no-prior-adapt" in help_text and "--prior" in everything:
        rows.append(("all together, the prior not adapted to the first pose",
                     everything + ("--no-prior-adapt",)))
    rows.append(("all together (continuous depth, evidence" +
                 (", re-acquisition" if paper else "") +
                 (", prior" if "--prior" in everything else "") +
                 (", anatomy" if "--anatomy" in everything else "") + ")", everything))
    return rows


def ablation_jobs(clips: list[Clip], variants: list[tuple[str, tuple]]) -> list[Job]:
    jobs = []
    for clip in clips:
        if not clip.held_out:
            continue  # held-out clips only
        for body in BODIES:
            for _, extra in variants:
                for cond in ABLATION_CONDITIONS:
                    jobs.append(Job(clip, clip.rel, body, BASELINE_COST, cond, False, extra))
    return jobs


def jobs_for(clips: list[Clip]) -> list[Job]:
    """Sections 1, 2 and 5: every clip, body, cost and condition; baselines from the velocity runs
    and, for the batch decoder, from every cost's run in the default conditions."""
    jobs = []
    for clip in clips:
        for body in BODIES:
            for cost in COSTS:
                for cond in ALL_CONDITIONS:
                    want = cost == BASELINE_COST or cond in (DEFAULT, INIT_NONE)
                    jobs.append(Job(clip, clip.rel, body, cost, cond, want))
    return jobs
