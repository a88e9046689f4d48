"""One epoch of a reproduction's run, step by step: what docs/results.md ("Why phase 2 covers less per epoch than
the avoider") reports of each method.

    python tools/step_by_step.py FOLDER ARENA EPOCH [--run R] [--method M ...]

Each epoch is replayed from the run's own files and checked against its run file (evite.experiment.replay), then
summarised by evite.experiment.mechanism.epoch_loop; one JSON line per method.
"""

import argparse
import json

from evite.experiment.layout import CONFIG_REMEDY
from evite.experiment.mechanism import epoch_loop
from evite.experiment.replay import replay, reproduction_sources
from evite.params import read_folder_config


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("arena")
    ap.add_argument("epoch", type=int)
    ap.add_argument("--run", type=int, default=0)
    ap.add_argument("--method", nargs="+", default=["im", "evite", "braitenberg", "curiosity"])
    a = ap.parse_args()
    config = read_folder_config(f"{a.folder}/config.toml", todo=CONFIG_REMEDY)
    for source in reproduction_sources(config, a.folder, arena=a.arena, methods=a.method, run=a.run):
        print(json.dumps({"method": source.method, "epoch": a.epoch, **epoch_loop(replay(source, a.epoch))}))


if __name__ == "__main__":
    main()
