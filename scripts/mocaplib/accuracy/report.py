"""The accuracy report, docs/ACCURACY.md: how it was made (command, commit, binary), the protocol,
the tables, the failed runs, and a link to the hand-written account of what the tables say
(docs/ACCURACY_ACCOUNT.md)."""
from __future__ import annotations

import datetime
import os
import shlex
import subprocess
from pathlib import Path

from mocaplib.accuracy.jobs import DEFAULT, INIT_NONE, Clip
from mocaplib.accuracy.runs import Outcome
from mocaplib.accuracy.tables import (Results, ablation_tables, calibration_tables, clip_list,
                                      clip_section, sensitivity_tables, summary_tables, table)
from mocaplib.paths import ROOT as REPO

ACCOUNT = REPO / "docs" / "ACCURACY_ACCOUNT.md"  # hand-written from the tables; not generated


def shown(args: tuple) -> str:
    """Arguments as the report prints them: paths inside the repository relative to it."""
    return " ".join(a.removeprefix(f"{REPO}/") for a in args)


def git(*args: str) -> str:
    """git's output in the repository, or "" if it fails."""
    try:
        p = subprocess.run(["git", "--no-optional-locks", "-C", str(REPO), *args],
                           capture_output=True, text=True, timeout=30)
        return p.stdout.strip() if p.returncode == 0 else ""
    except (OSError, subprocess.SubprocessError):
        return ""


PROTOCOL = """\
## Protocol

Every number comes from `mocap eval` (tools/eval): a motion-capture clip is turned into what a
camera would see, the 3D motion is reconstructed from that 2D, and the result is measured against
the clip.

- **Scale**: each clip is scaled so that the largest head-above-lower-ankle height over the clip
  is 1.62 m (the head-to-ankle height of a 1.70 m person); 1.70 m = 400 px, so 1 px = 4.25 mm.
  Image 640 x 480 px, the subject's mean bounding-box centre at the image centre.
- **Camera**: orthographic, in front of the subject's facing in the first frame (the horizontal
  perpendicular of the shoulder and hip lines), orbited by the **yaw** about the vertical.
  The box's real camera is a pinhole one. Through a pinhole camera 3 m away, MPJPE roughly
  doubles (`mocap eval --perspective`; docs/RECONSTRUCTION.md).
- **Timing**: resampled to 30 fps (linear interpolation between clip frames; the 120 fps CMU
  clips keep every 4th frame). The online decoder gives frame t's pose at frame t + **lag**.
- **Noise**: independent Gaussian noise of std. dev. **noise** px on every 2D image coordinate
  (fixed seed 1, so all costs and baselines of a condition see the same noise).
- **Init**: `truth` gives the decoder the first frame's true signs; `none` does not.
- **Flip accuracy**: share of link-frames whose estimated depth sign (child minus parent, along
  the camera axis) is right, among the link-frames whose true |dz| >= 0.1 x the link length (links
  nearly in the image plane are not counted). An estimate with dz = 0 (clamped: the 2D projection
  is at least as long as the link, so no sign can be given) counts as wrong; **flip acc.
  (decided)** leaves those link-frames out, and the undecided share is given per table.
- **MPJPE**: mean 3D joint position error after aligning the neck, mm. **PA-MPJPE**: after a
  similarity (Procrustes, with scale) alignment per frame. **MPJVE**: mean error of the per-frame
  joint displacement (neck-relative), mm per frame at 30 fps.
- **Decoders and baselines** (the baselines use the same 2D, lengths and geometry as the decoder):
  - *online*: the flip decoder with the given cost (depth_change, velocity, angular, hmm) and lag;
  - *batch*: the same decoder and cost over the whole clip at once (offline; its cost's run);
  - *per_frame*: per frame, of the sign combinations that pass the joint-limit and collision
    constraints, the one with most links toward the camera (no temporal model);
  - *toward_camera*: every link toward the camera, no constraints;
  - *keep_first*: the first frame's true signs kept for the whole clip (init truth only);
  - *true_signs*: the true signs with the clamp (dz = sqrt(L^2 - l^2), 0 when l >= L);
  - *true_signs_continuous*, *keep_first_continuous*: the true signs (the first frame's signs)
    where the decoder's geometry has two states, through the continuous depth model
    (core/depth_model.h): what the sign choice alone cannot beat.
  The baselines other than batch do not depend on the cost; they come from the velocity runs.
- **Conditions**: one factor varied at a time around the default noise 1 px, yaw 0, lag 10:
  noise 0, 1, 2; yaw 30, 60; lag 5, 30; all with init truth; plus the default with init none.
- **Depth**: `continuous` (the default) outputs every link's signed depth from the fixed-lag
  smoother (no clamp); `--depth clamp` is the paper's. The ablation (section 3) switches each
  idea on alone on top of the paper's decoder (velocity cost, constraints, clamp), on the ten
  held-out clips only.
- **Evidence** (`--evidence occlusion`): occlusion cues simulated from the true 3D pose where
  the image segments of a forearm and the head, the other forearm, the torso region or (full
  body) the pelvis overlap: an idealised tracker, right except for a chosen share reversed at
  random (`--evidence-error`), confidence 1 - error (at most 0.99). `--evidence scale`: scale
  cues under weak perspective, simulated from the true depths of the head, the hands and (full
  body) the feet against the waist's (the belt), the camera 3 m away and each size ratio off by
  5% (white, per frame; `--camera-distance`, `--size-error`, `--size-drift`); the decoder's
  weight for them (256) was chosen on the training split (docs/RECONSTRUCTION.md).
- **Means** are unweighted means over clips of each clip's value. "decode µs/frame" is the online
  decoder's time with the runs sharing the CPU (indicative only).
- "truth infeasible" (clip list) is the share of frames whose true signs the decoder's constraints
  reject (from the default velocity run).
"""


def account_link(out_path: Path) -> str:
    """A Markdown link to the account (relative from a report in the repository), or "" if there
    is none."""
    if not ACCOUNT.is_file():
        return ""
    inside = out_path.resolve().is_relative_to(REPO)
    target = Path(os.path.relpath(ACCOUNT, out_path.resolve().parent)) if inside else ACCOUNT
    return f"[account]({target.as_posix()})"


def write_report(out_path: Path, clips: list[Clip], outcomes: list[Outcome], argv: list[str],
                 commit: str, dirty: bool, digest: str, binary: Path, wall_s: float,
                 variants: list) -> None:
    res = Results(outcomes)
    now = datetime.datetime.now(datetime.timezone.utc)
    failures = [o for o in outcomes if not o.ok]
    cached = sum(o.cached for o in outcomes)
    shas = {}
    for o in outcomes:
        if o.ok:
            shas[o.binary_sha or "unknown"] = shas.get(o.binary_sha or "unknown", 0) + 1

    lines = ["# Accuracy", "",
             "Generated by `" + " ".join(["scripts/accuracy"] + [shlex.quote(a) for a in argv]) +
             "` (Python, standard library; run it from the repository root to regenerate this "
             "file).", ""]
    account = account_link(out_path)
    if account:
        lines += ["The protocol below says how every figure is measured; what the tables say, "
                  f"idea by idea, and what was tried and failed is the hand-written {account}.",
                  ""]
    lines += [f"- mocap commit: `{commit or 'unknown'}`" +
             (" (the working tree had uncommitted changes)" if dirty else ""),
             f"- date: {now.strftime('%Y-%m-%d %H:%M UTC')}",
             f"- mocap binary: `{binary.relative_to(REPO) if binary.is_relative_to(REPO) else binary}`"
             f", sha256 `{digest[:16]}`",
             f"- runs: {len(outcomes)} ({cached} from the cache, {len(failures)} failed); "
             f"wall time of this invocation {wall_s / 60:.1f} min", ""]
    if len(shas) > 1 or (shas and digest not in shas):
        lines += ["**Note**: cached results from more than one mocap binary are mixed here: " +
                  ", ".join(f"`{s[:16]}` ({n} runs)" for s, n in sorted(shas.items())) +
                  ". Rerun with `--fresh` for results from one binary.", ""]
    lines += [PROTOCOL]

    core = [c for c in clips if c.held_out]
    others: dict[str, list[Clip]] = {}
    for c in clips:
        if not c.held_out:
            others.setdefault(c.group or "(top level)", []).append(c)
    groups = []
    if core:
        groups.append((f"the {len(core)} clips of bandai_namco/ and cmu_creativeinquiry/", core))
    for g, cs in others.items():
        groups.append((f"the {len(cs)} clips of {g}/", cs))

    lines += ["## Clips", ""]
    lines += clip_list(res, clips)
    bandai = [c for c in clips if c.bandai]
    if bandai:
        lines += ["Note: the bandai_namco/ clips (Bandai-Namco Research Motiondataset, "
                  "© 2022 Bandai Namco Research Inc.) are licensed CC BY-NC 4.0 and are used here "
                  "for evaluation only; their rows are marked in the clip list and per-clip "
                  "sections.", ""]

    lines += ["## 1. Summary, default condition", ""]
    for init_cond in (DEFAULT, INIT_NONE):
        for title, cs in groups:
            lines += [f"### Mean over {title}, init {init_cond.init}", ""]
            if any(c.bandai for c in cs):
                lines += [f"({sum(c.bandai for c in cs)} of these are Bandai-Namco clips, "
                          "CC BY-NC 4.0, evaluation only.)", ""]
            lines += summary_tables(res, cs, init_cond)

    if groups:
        title, cs = groups[0]
        lines += ["## 2. Sensitivity", "",
                  f"Mean over {title}; one factor varied at a time around the default, init truth "
                  "(the last row: the default with init none). Flip = flip accuracy.", ""]
        lines += sensitivity_tables(res, cs)

    core_clips = [c for c in clips if c.held_out]
    if variants and core_clips:
        lines += ["## 3. Ablation", "",
                  f"Mean over the {len(core_clips)} held-out clips of bandai_namco/ and "
                  "cmu_creativeinquiry/ (no prior is learned from them). Each row switches one "
                  "idea on (or, for the constraints, off) on top of the paper's decoder; the "
                  "last variant has everything on. Each run: `mocap eval --paper --bvh CLIP --body BODY "
                  "--noise N --yaw Y --lag 10 --init INIT --cost velocity --no-baselines` plus "
                  "the variant's arguments:", ""]
        lines += [f"- {label}: `{shown(extra) or '(defaults)'}`" for label, extra in variants]
        lines += [""]
        lines += ablation_tables(res, core_clips, variants)
        if account:
            lines += [f"What each idea bought, and what failed: the {account}, hand-written from "
                      "these tables.", ""]
        everything = variants[-1][1]  # all together: the box's configuration
        lines += ["## 4. Confidence calibration", "",
                  "Per-link sign confidence (`sign_confidence` in PoseEstimate) against the "
                  "observed share of right signs, over the link-frames flip accuracy counts, on "
                  "the held-out clips, everything on (`" + shown(everything) + "`; the "
                  "tables are fitted on cmu_more/ by `scripts/fit_confidence`, each clip scored "
                  "by a learned prior that did not see it). ECE: expected calibration error.", ""]
        lines += calibration_tables(res, core_clips, everything)

    lines += ["## 5. Per clip", "",
              "Each cell: flip accuracy / MPJPE (mm). Costs: the online decoder with that cost; "
              "toward_camera, keep_first, true_signs: the baselines (from the velocity runs). "
              "\"fail\": the run failed (see Failures); \"–\": no value.", ""]
    for c in clips:
        lines += clip_section(res, c)

    lines += ["## Failures", ""]
    if failures:
        lines += [f"{len(failures)} runs failed; they are shown as \"fail\" above and left out of "
                  "the means.", ""]
        rows = [[f.job.rel, f"`{f.job.describe()}`", f.error.replace("|", "\\|")]
                for f in sorted(failures, key=lambda f: f.job.key())]
        lines += [table(["clip", "command", "error"], rows, ["l", "l", "l"]), ""]
    else:
        lines += ["None.", ""]

    out_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_path.with_name(out_path.name + ".tmp")
    tmp.write_text("\n".join(lines).rstrip() + "\n")
    tmp.replace(out_path)


