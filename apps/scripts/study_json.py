"""Reading `camnet experiment explore` study JSON for the figure scripts (explore_figures.py,
adaptive_figures.py): a missing or malformed file is an error naming it, exit status 1."""

import json
import sys


def fail(prog, message):
    print(f"{prog}: {message}", file=sys.stderr)
    sys.exit(1)


def load_study(path, prog):
    try:
        with open(path) as f:
            study = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(prog, f"{path}: {e}")
    if not isinstance(study, dict) or study.get("format") != "camnet-explore-study":
        fail(prog, f"{path}: not a camnet explore study (key 'format')")
    for key in ("summary", "runs", "options"):
        if key not in study:
            fail(prog, f"{path}: key '{key}' missing")
    return study


def failed_runs_lines(studies):
    """Markdown lines listing the studies' failed runs (key 'failed_runs'; none in studies
    written before it existed): they are in no table, so the reader is told which are missing."""
    lines = []
    for path, study in studies:
        for f in study.get("failed_runs", []):
            driven = f" ({f['driven_by']}-driven)" if "driven_by" in f else ""
            lines.append(f"- {path}: {f['world_class']} {f['size']}, seed {f['seed']}, "
                         f"{f['strategy']}{driven}: {f['error']}")
    if not lines:
        return []
    return ["", f"Failed runs, in no table above ({len(lines)}):", ""] + lines
