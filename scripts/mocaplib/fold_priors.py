"""The two fold priors of the training split (mocaplib.clips: fold A = CMU subject 5, fold B the
other cmu_more/ clips), trained by `mocap prior-train` into one folder."""
from __future__ import annotations

from pathlib import Path

from mocaplib import runner
from mocaplib.clips import folds
from mocaplib.paths import DATA


def train(binary: str, out: Path, train_args: list[str] = (), reuse: bool = False,
          data: Path = DATA) -> Path:
    """out/trained_on_A.bin and out/trained_on_B.bin (kept if there and reuse); out."""
    out.mkdir(parents=True, exist_ok=True)
    for name, fold in folds(data):
        if reuse and (out / name).is_file():
            continue
        if not fold:
            raise runner.RunFailed([binary, "prior-train"], f"no training clips for {name} under "
                                   f"{data} (the shared data beside the checkout)")
        cmd = [binary, "prior-train", "--out", out / name] + list(train_args)
        for c in fold:
            cmd += ["--bvh", c]
        runner.run(cmd)
    return out
