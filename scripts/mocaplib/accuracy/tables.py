"""The accuracy report's Markdown tables, from the runs' outcomes: means over clips per method and
metric (a "*" where a clip's value is missing), per-clip cells, the ablation and the confidence
calibration."""
from __future__ import annotations

import math

from mocaplib.accuracy.jobs import (ABLATION_CONDITIONS, ALL_CONDITIONS, BASELINE_COST,
                                    BASELINES_NONE, BASELINES_TRUTH, BODIES, COSTS, DEFAULT,
                                    INIT_NONE, METRICS, Clip, Condition, num)
from mocaplib.accuracy.runs import Outcome

DASH = "–"


def is_num(x: object) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def fmt(x: object, metric: str, flip_digits: int = 3) -> str:
    if not is_num(x):
        return DASH
    if metric.startswith("flip"):
        return f"{x:.{flip_digits}f}"
    if metric == "decode_us_per_frame":
        return f"{x:.0f}"
    return f"{x:.0f}"


class Results:
    def __init__(self, outcomes: list[Outcome]):
        self.by = {(o.job.rel, o.job.body, o.job.cost, o.job.cond, o.job.extra): o
                   for o in outcomes}

    def outcome(self, rel, body, cost, cond, extra=()) -> Outcome | None:
        return self.by.get((rel, body, cost, cond, extra))

    def value(self, rel, body, cost, cond, method, metric, extra=()):
        """(value or None, failed?) for method 'online', 'batch' or a baseline name."""
        if method not in ("online", "batch"):
            cost = BASELINE_COST
        o = self.outcome(rel, body, cost, cond, extra)
        if o is None or not o.ok:
            return None, True
        r = o.result if method == "online" else (o.result.get("baselines") or {}).get(method)
        if not isinstance(r, dict):
            return None, False
        v = r.get(metric)
        return (v if is_num(v) else None), False


def mean_cell(res: Results, clips: list[Clip], body, cost, cond, method, metric, notes: set,
              flip_digits: int = 3, extra: tuple = ()) -> str:
    vals, failed, null = [], 0, 0
    for c in clips:
        v, f = res.value(c.rel, body, cost, cond, method, metric, extra)
        if v is not None:
            vals.append(v)
        elif f:
            failed += 1
        else:
            null += 1
    if not vals:
        return "fail" if failed else DASH
    text = fmt(sum(vals) / len(vals), metric, flip_digits)
    if len(vals) < len(clips):
        text += "*"
        notes.add(f"\\* mean over fewer than the {len(clips)} clips in at least one cell "
                  f"(a run failed or the value was null).")
    return text


def table(header: list[str], rows: list[list[str]], align: list[str] | None = None) -> str:
    align = align or ["l"] + ["r"] * (len(header) - 1)
    sep = ["---:" if a == "r" else "---" for a in align]
    out = ["| " + " | ".join(header) + " |", "| " + " | ".join(sep) + " |"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


METRIC_HEADERS = {"flip_accuracy": "flip acc.", "flip_accuracy_decided": "flip acc. (decided)",
                  "mpjpe_mm": "MPJPE mm", "pa_mpjpe_mm": "PA-MPJPE mm",
                  "mpjve_mm": "MPJVE mm/frame", "decode_us_per_frame": "decode µs/frame"}


def summary_tables(res: Results, clips: list[Clip], cond: Condition) -> list[str]:
    out = []
    baselines = BASELINES_TRUTH if cond.init == "truth" else BASELINES_NONE
    for body in BODIES:
        notes: set = set()
        rows = []
        for cost in COSTS:
            rows.append([f"{cost} (online, lag {cond.lag})"] +
                        [mean_cell(res, clips, body, cost, cond, "online", m, notes)
                         for m in METRICS + ("decode_us_per_frame",)])
        for cost in COSTS:
            rows.append([f"batch, {cost}"] +
                        [mean_cell(res, clips, body, cost, cond, "batch", m, notes)
                         for m in METRICS] + [DASH])
        for b in baselines:
            rows.append([b] + [mean_cell(res, clips, body, BASELINE_COST, cond, b, m, notes)
                               for m in METRICS] + [DASH])
        und = mean_cell(res, clips, body, BASELINE_COST, cond, "online", "flip_undecided_share",
                        notes)
        out.append(f"**{body} body**: noise {num(cond.noise)} px, yaw {num(cond.yaw)}, lag "
                   f"{cond.lag}, init {cond.init}. Undecided share of the counted link-frames "
                   f"(mean): {und}.\n")
        out.append(table(["method"] + [METRIC_HEADERS[m] for m in METRICS +
                                       ("decode_us_per_frame",)], rows))
        out += ["", *sorted(notes), ""] if notes else [""]
    return out


def sensitivity_tables(res: Results, clips: list[Clip]) -> list[str]:
    out = []
    for body in BODIES:
        notes: set = set()
        header = ["condition"]
        for cost in COSTS:
            header += [f"{cost} flip", f"{cost} MPJPE"]
        rows = []
        for cond in ALL_CONDITIONS:
            row = [cond.label]
            for cost in COSTS:
                row += [mean_cell(res, clips, body, cost, cond, "online", "flip_accuracy", notes),
                        mean_cell(res, clips, body, cost, cond, "online", "mpjpe_mm", notes)]
            rows.append(row)
        out.append(f"**{body} body** (online decoder; MPJPE in mm)\n")
        out.append(table(header, rows))
        out += ["", *sorted(notes), ""] if notes else [""]
    return out


def pair(res: Results, rel, body, cost, cond, method) -> str:
    if method == "keep_first" and cond.init != "truth":
        return "n/a"
    f, failed = res.value(rel, body, cost, cond, method, "flip_accuracy")
    if failed:
        return "fail"
    m, _ = res.value(rel, body, cost, cond, method, "mpjpe_mm")
    return f"{fmt(f, 'flip', 2)} / {fmt(m, 'mpjpe_mm')}"


def clip_section(res: Results, clip: Clip) -> list[str]:
    out = [f"### {clip.rel}", ""]
    o = res.outcome(clip.rel, "full", BASELINE_COST, DEFAULT) or \
        res.outcome(clip.rel, "upper", BASELINE_COST, DEFAULT)
    facts = []
    if clip.source_frames is not None and clip.source_fps:
        facts.append(f"source {clip.source_frames} frames at {clip.source_fps:.0f} fps")
    if o is not None and o.ok:
        facts.append(f"evaluated {o.result.get('frames')} frames at "
                     f"{o.result.get('fps', 30):g} fps")
        if o.result.get("skeleton"):
            facts.append(f"skeleton {o.result['skeleton']}")
    if clip.bandai:
        facts.append("**Bandai-Namco Research Motiondataset, CC BY-NC 4.0: evaluation only**")
    out += ["; ".join(facts) + ".", ""]
    header = ["body", "condition"] + list(COSTS) + ["toward_camera", "keep_first", "true_signs"]
    rows = []
    for body in BODIES:
        for cond in ALL_CONDITIONS:
            rows.append([body, cond.label] +
                        [pair(res, clip.rel, body, cost, cond, "online") for cost in COSTS] +
                        [pair(res, clip.rel, body, BASELINE_COST, cond, b)
                         for b in ("toward_camera", "keep_first", "true_signs")])
    out.append(table(header, rows, ["l", "l"] + ["r"] * (len(header) - 2)))
    out.append("")
    return out


def clip_list(res: Results, clips: list[Clip]) -> list[str]:
    rows = []
    for c in clips:
        ev = DASH
        inf = {}
        for body in BODIES:
            o = res.outcome(c.rel, body, BASELINE_COST, DEFAULT)
            if o is not None and o.ok:
                ev = str(o.result.get("frames", DASH))
                inf[body] = o.result.get("truth_infeasible_share")
        src = (f"{c.source_frames} @ {c.source_fps:.0f}" if c.source_frames and c.source_fps
               else DASH)
        rows.append([c.rel, "CC BY-NC 4.0, evaluation only" if c.bandai else "", src, ev,
                     fmt(inf.get("upper"), "flip", 2), fmt(inf.get("full"), "flip", 2)])
    return [table(["clip", "licence note", "source frames @ fps", "frames @ 30 fps",
                   "truth infeasible, upper", "truth infeasible, full"], rows,
                  ["l", "l", "r", "r", "r", "r"]), ""]


def ablation_tables(res: Results, clips: list[Clip], variants) -> list[str]:
    out = []
    for body in BODIES:
        notes: set = set()
        header = ["variant"] + [c.label for c in ABLATION_CONDITIONS]
        rows = []
        for label, extra in variants:
            row = [label]
            for cond in ABLATION_CONDITIONS:
                f = mean_cell(res, clips, body, BASELINE_COST, cond, "online", "flip_accuracy",
                              notes, 2, extra)
                m = mean_cell(res, clips, body, BASELINE_COST, cond, "online", "mpjpe_mm",
                              notes, 2, extra)
                row.append(f"{f} / {m}")
            rows.append(row)
        # What the sign choice cannot beat, with the clamp and with continuous depth (from the
        # default runs of sections 1-2 where they exist).
        for b in ("true_signs", "true_signs_continuous", "keep_first_continuous"):
            row = [f"baseline: {b}"]
            for cond in ABLATION_CONDITIONS:
                if b.startswith("keep_first") and cond.init != "truth":
                    row.append("n/a")
                    continue
                base = next((c for c in ALL_CONDITIONS if (c.noise, c.yaw, c.lag, c.init) ==
                             (cond.noise, cond.yaw, cond.lag, cond.init)), None)
                if base is None:
                    row.append(DASH)
                    continue
                f = mean_cell(res, clips, body, BASELINE_COST, base, b, "flip_accuracy", notes, 2)
                m = mean_cell(res, clips, body, BASELINE_COST, base, b, "mpjpe_mm", notes, 2)
                row.append(f"{f} / {m}")
            rows.append(row)
        out.append(f"**{body} body**: flip accuracy / MPJPE (mm), mean over the clips, lag 10.\n")
        out.append(table(header, rows, ["l"] + ["r"] * len(ABLATION_CONDITIONS)))
        out += ["", *sorted(notes), ""] if notes else [""]
    return out


def calibration_tables(res: Results, clips: list[Clip], extra: tuple = ()) -> list[str]:
    """Pooled over clips: predicted confidence per bin against the observed share right, for the
    runs with `extra` (the ablation's everything-on variant: the box's configuration)."""
    out = []
    conds = [c for c in ABLATION_CONDITIONS if c.noise == 1 and c.yaw == 0] if extra else \
        [DEFAULT, INIT_NONE]
    for cond in sorted(conds, key=lambda c: c.init != "truth"):
        header = ["body", "signs", "link-frames"] + [f"{0.5 + 0.1 * b:.1f}-{0.6 + 0.1 * b:.1f}"
                                                     for b in range(5)] + ["ECE"]
        rows = []
        for body in BODIES:
            for part, key in (("all", None), ("decided by the search", "decided"),
                              ("in the plane (smoother)", "in_plane")):
                count = [0] * 5
                pred = [0.0] * 5
                right = [0.0] * 5
                total = 0
                for c in clips:
                    o = res.outcome(c.rel, body, BASELINE_COST, cond, extra)
                    if o is None or not o.ok or "calibration" not in o.result:
                        continue
                    cal = o.result["calibration"]
                    cal = cal[key] if key else cal
                    total += cal.get("link_frames", 0)
                    for i, b in enumerate(cal["bins"][:5]):
                        n = b.get("count", 0)
                        if n:
                            count[i] += n
                            pred[i] += b["mean_confidence"] * n
                            right[i] += b["accuracy"] * n
                cells = []
                ece = 0.0
                for i in range(5):
                    if count[i]:
                        cells.append(f"{pred[i] / count[i]:.2f} → {right[i] / count[i]:.2f} "
                                     f"({count[i]})")
                        ece += abs(pred[i] - right[i])
                    else:
                        cells.append(DASH)
                rows.append([body, part, str(total)] + cells +
                            [f"{ece / total:.3f}" if total else DASH])
        out.append(f"**init {cond.init}** (noise 1, yaw 0, lag 10): each cell is mean predicted "
                   "confidence → observed share of right signs (link-frames), pooled over the "
                   "clips.\n")
        out.append(table(header, rows, ["l", "l", "r"] + ["r"] * 6))
        out.append("")
    return out
