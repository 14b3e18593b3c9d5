"""Probe every numeric plant parameter of four plants at extreme finite values.

Each run is `hpct run CONFIG --set timing.duration=0.3 --set disturbances=[] --set
plant.params.KEY=VALUE --json` in its own process (so an abort or a hang is seen, not
suffered), with VALUE 1e12 and 1e-12 for a float parameter and 10^9 for an integer one.
One JSON line per run: exit code, the run's status, whether a traceback was printed, and
the last line of stderr. See docs/reliability.md for what it found.

    python docs/scripts/probe_plant_params.py > probe.jsonl      # about 10 min
"""

from __future__ import annotations

import json
import subprocess

import hpct

CONFIGS = {"pendulum": "configs/pendulum.yaml", "backhoe": "configs/backhoe.yaml",
           "biped": "configs/biped2d.yaml", "quadruped": "configs/quadruped.yaml"}


def probe(config: str, key: str, value: float) -> dict[str, object]:
    args = ["hpct", "run", config, "--set", "timing.duration=0.3", "--set", "disturbances=[]",
            "--set", f"plant.params.{key}={value}", "--json"]
    try:
        r = subprocess.run(args, capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        return {"rc": "timeout", "status": None, "traceback": False, "last": ""}
    try:
        status = json.loads(r.stdout).get("status")
    except ValueError:
        status = None  # refused (nothing on stdout), or stdout is not JSON
    lines = r.stderr.strip().splitlines()
    return {"rc": r.returncode, "status": status, "traceback": "Traceback" in r.stderr,
            "last": lines[-1][:200] if lines else ""}


def main() -> None:
    for name, config in CONFIGS.items():
        params = hpct.load(config).resolved.params
        for key in type(params).model_fields:
            v = getattr(params, key)
            if isinstance(v, bool) or not isinstance(v, int | float):
                continue
            for value in (1e12, 1e-12) if isinstance(v, float) else (10**9,):
                row = {"plant": name, "key": key, "value": value, **probe(config, key, value)}
                print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
