"""Ground tracks of a navigation config over seeds, with its food blobs and landmarks.

    python docs/scripts/navigation_tracks.py CONFIG [--seeds 0-9] [--runs DIR] [-o FILE.png]

Each seed is run (or read from ``DIR/<config>-<seed>/trace.csv`` when ``--runs`` names
folders written by ``hpct run --out``), and its body track is drawn with the blobs the
seed scattered (filled: eaten, hollow: left) and the landmarks.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import hpct
from hpct.backends.legged.objects import scatter
from hpct.experiment import Streams


def _track(config: Path, seed: int, runs: Path | None) -> tuple[np.ndarray, np.ndarray]:
    trace = None if runs is None else runs / f"{config.stem}-{seed}" / "trace.csv"
    if trace is not None and trace.exists():
        with open(trace) as fh:
            rows = csv.DictReader(fh)
            xy = [(float(r["body.x"]), float(r["body.y"])) for r in rows]
        a = np.array(xy)
        return a[:, 0], a[:, 1]
    result = hpct.load(config, seed=seed).run()
    cols = result.rollout.columns()
    return cols["body.x"], cols["body.y"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", type=Path)
    ap.add_argument("--seeds", default="0-9", help="a range a-b or a list a,b,c")
    ap.add_argument("--runs", type=Path, default=None, help="folders of hpct run --out")
    ap.add_argument("-o", "--output", type=Path, default=None)
    args = ap.parse_args()
    if "-" in args.seeds:
        lo, hi = (int(s) for s in args.seeds.split("-"))
        seeds = list(range(lo, hi + 1))
    else:
        seeds = [int(s) for s in args.seeds.split(",")]
    params = hpct.load(args.config).resolved.params  # validated, with defaults
    objects = params.objects  # type: ignore[attr-defined]  # a legged plant's
    food = objects.food
    eat = 0.15 if food is None else food.eat_radius
    cols = min(5, len(seeds))
    rows = -(-len(seeds) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 3.0 * rows), squeeze=False)
    for ax, seed in zip(axes.ravel(), seeds, strict=False):
        x, y = _track(args.config, seed, args.runs)
        ax.plot(x, y, lw=1.0, color="tab:blue")
        ax.plot(x[0], y[0], "k^", ms=5)
        if food is not None:
            blobs = scatter(food, Streams.from_seed(seed).plant)  # the plant's own stream
            near = np.hypot(blobs[:, None, 0] - x[None], blobs[:, None, 1] - y[None]).min(1)
            eaten = near <= eat
            ax.scatter(blobs[eaten, 0], blobs[eaten, 1], c="tab:green", s=25)
            ax.scatter(blobs[~eaten, 0], blobs[~eaten, 1], facecolors="none",
                       edgecolors="tab:green", s=25)
            ax.set_title(f"seed {seed}: {int(eaten.sum())} of {len(blobs)} eaten", fontsize=9)
        else:
            ax.set_title(f"seed {seed}", fontsize=9)
        for lx, ly in objects.landmarks:
            ax.plot(lx, ly, "rs", ms=6)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[len(seeds):]:
        ax.axis("off")
    fig.suptitle(f"{args.config.stem}: body ground tracks (m)", fontsize=10)
    fig.tight_layout()
    out = args.output or Path(f"{args.config.stem}_tracks.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
