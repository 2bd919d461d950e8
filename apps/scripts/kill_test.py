#!/usr/bin/env python3
"""SIGKILL crash-safety test of camnet's outputs (docs/reliability.md, Crash safety).

Kills `camnet map --backend both`, `camnet compare`, `camnet calibrate` and `camnet simulate
--render` at random (seeded) moments of a run on a small scenario, then checks that the output
folder is either absent or complete and byte-identical to an uninterrupted run's (the `*_time_s`
timing fields of metrics.json excluded, as they differ between any two runs), and that a rerun
after the kill succeeds and matches. Half of the runs start with a complete folder of an older
run (another seed) at --out: after the kill that folder must be the old one or the new one,
never a mix.

    make killtest                      # or:
    apps/scripts/kill_test.py --camnet build/release/bin/camnet --kills 52 --seed 1

Exits 0 when every kill passed, 1 otherwise (each failure printed).
"""

import argparse
import json
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOURCE_DIR = Path(__file__).resolve().parents[2]
COMMANDS = ["map", "compare", "calibrate", "simulate"]
OLD_SEED = 97  # the "older run" whose folder a killed run may be replacing

# simulate --render: two of small_loop's cameras, part of its route, one lap, 5 calibration
# images: a run renders about two dozen 640x480 images in about a second.
RENDER_SCENARIO = """name: kill_render
seed: 4
target: {target}
odometry_noise: {{k_d: 4.0e-4, k_r: 7.76e-5, k_drift: 3.05e-5}}
observation: {{pixel_sigma: 0.3}}
calibration: {{manoeuvre: rotation, images: 5}}
world:
  type: waypoints
camera_defaults:
  resolution: [640, 480]
  intrinsics: [790, 790, 319.5, 239.5]
  distortion: [-0.05, 0.02, 0.0, 0.0, 0.0]
cameras:
  - {{id: 0, position: [4.0, 5.5, 2.1], look_at: [4.0, 4.0, 0.49]}}
  - {{id: 1, position: [-1.4, 2.0, 2.2], look_at: [0.0, 2.0, 0.49]}}
start: [8.0, 2.0, 90.0]
route:
  laps: 1
  waypoints:
    - [8.0, 4.0]
    - [0.0, 4.0]
    - [0.0, 0.0]
"""


def normalized(rel, data):
    """The bytes compared for a file: metrics.json without its timing fields."""
    if not rel.endswith("metrics.json"):
        return data

    def drop(node):
        if isinstance(node, dict):
            return {k: drop(v) for k, v in node.items() if not k.endswith("_time_s")}
        if isinstance(node, list):
            return [drop(v) for v in node]
        return node

    try:
        return json.dumps(drop(json.loads(data)), sort_keys=True).encode()
    except ValueError:
        return b"not json: " + data


def snapshot(folder):
    """{relative path: normalized bytes} of every file under `folder`, or None if absent."""
    folder = Path(folder)
    if not folder.exists():
        return None
    files = {}
    for path in sorted(folder.rglob("*")):
        if path.is_file():
            rel = str(path.relative_to(folder))
            files[rel] = normalized(rel, path.read_bytes())
        elif not path.is_dir():
            files[str(path.relative_to(folder))] = b"<not a file>"
    return files


def difference(a, b):
    """'' if the snapshots are equal, else what differs first."""
    if a == b:
        return ""
    if a is None or b is None:
        return "one is absent"
    only = sorted(set(a) ^ set(b))
    if only:
        return "files in one only: " + ", ".join(only[:5])
    changed = [rel for rel in a if a[rel] != b[rel]]
    return "files differ: " + ", ".join(changed[:5])


def mixture(now, new, old):
    """Which files of a folder that is neither run's match the new run's, the old one's, neither."""
    kinds = {"new": [], "old": [], "neither": []}
    for rel, data in sorted(now.items()):
        kind = "new" if new.get(rel) == data else "old" if old.get(rel) == data else "neither"
        kinds[kind].append(rel)
    missing = sorted(set(new) - set(now))
    parts = ["%d %s: %s" % (len(v), k, ", ".join(v[:4])) for k, v in kinds.items() if v]
    if missing:
        parts.append("%d missing: %s" % (len(missing), ", ".join(missing[:4])))
    return "; ".join(parts)


class Runner:
    def __init__(self, camnet, work):
        self.camnet = camnet
        self.work = work
        target = SOURCE_DIR / "config" / "target_paper.yaml"
        self.render_yaml = work / "render.yaml"
        self.render_yaml.write_text(RENDER_SCENARIO.format(target=target))
        self.small_loop = SOURCE_DIR / "tests" / "pipeline" / "small_loop.yaml"

    def argv(self, command, out, old=False):
        dataset = self.work / ("dataset_old" if old else "dataset")
        c = [self.camnet]
        if command == "map":
            return c + ["map", "--dataset", str(dataset), "--out", str(out), "--backend", "both",
                        "--quiet"]
        if command == "compare":
            return c + ["compare", "--dataset", str(dataset), "--out", str(out), "--quiet"]
        if command == "calibrate":
            return c + ["calibrate", "--dataset", str(dataset), "--out", str(out)]
        seed = [] if not old else ["--seed", str(OLD_SEED)]
        return c + ["simulate", "--scenario", str(self.render_yaml), "--out", str(out),
                    "--render", "--threads", "2", "--quiet", "--overwrite"] + seed

    def run(self, argv):
        result = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        if result.returncode != 0:
            raise RuntimeError("failed (exit %d): %s\n%s" % (
                result.returncode, " ".join(argv), result.stdout.decode(errors="replace")))


def clean(out):
    for path in (out, Path(str(out) + ".partial")):
        shutil.rmtree(path, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--camnet", default=str(SOURCE_DIR / "build/release/bin/camnet"))
    parser.add_argument("--kills", type=int, default=52, help="SIGKILLs to deliver mid-run")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--work", help="working folder (default: a fresh temporary one)")
    parser.add_argument("--keep", action="store_true", help="keep the working folder")
    parser.add_argument("--commands", default=",".join(COMMANDS),
                        help="comma-separated subset of " + ",".join(COMMANDS))
    args = parser.parse_args()
    commands = args.commands.split(",")
    if not commands or any(c not in COMMANDS for c in commands):
        parser.error("--commands: a subset of " + ",".join(COMMANDS))

    work = Path(args.work) if args.work else Path(tempfile.mkdtemp(prefix="camnet_killtest_"))
    work.mkdir(parents=True, exist_ok=True)
    runner = Runner(args.camnet, work)
    failures = []
    try:
        # Two datasets (the new run's and an older run's) and every command's uninterrupted
        # output, each twice: the comparison is meaningless unless a run is deterministic.
        runner.run([args.camnet, "simulate", "--scenario", str(runner.small_loop), "--out",
                    str(work / "dataset"), "--quiet"])
        runner.run([args.camnet, "simulate", "--scenario", str(runner.small_loop), "--out",
                    str(work / "dataset_old"), "--quiet", "--seed", str(OLD_SEED)])
        reference, old_reference, seconds = {}, {}, {}
        for command in commands:
            for name, old in ((command, False), (command + "_old", True), (command + "_again", False)):
                out = work / "reference" / name
                start = time.monotonic()
                runner.run(runner.argv(command, out, old))
                if name == command:
                    seconds[command] = time.monotonic() - start
            reference[command] = snapshot(work / "reference" / command)
            old_reference[command] = snapshot(work / "reference" / (command + "_old"))
            again = snapshot(work / "reference" / (command + "_again"))
            if difference(reference[command], again):
                raise RuntimeError("%s is not deterministic: %s" % (
                    command, difference(reference[command], again)))
            if not difference(reference[command], old_reference[command]):
                raise RuntimeError("%s: the older run's output equals the new one's" % command)
            print("reference %-9s %5.2f s, %3d files" % (
                command, seconds[command], len(reference[command])), flush=True)

        rng = random.Random(args.seed)
        tally = {c: {"kills": 0, "finished": 0, "absent": 0, "old": 0, "new": 0}
                 for c in commands}
        kills = 0
        k = -1
        # Runs that end before their kill moment are checked too but not counted as kills.
        while kills < args.kills and k < 4 * args.kills:
            k += 1
            command = commands[k % len(commands)]
            with_old = rng.random() < 0.5
            delay = rng.uniform(0.0, seconds[command])
            out = work / "run" / command / "out"
            clean(out)
            out.parent.mkdir(parents=True, exist_ok=True)
            if with_old:
                shutil.copytree(work / "reference" / (command + "_old"), out)
            process = subprocess.Popen(runner.argv(command, out), stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL)
            try:
                process.wait(timeout=delay)
                tally[command]["finished"] += 1  # done before its kill moment
            except subprocess.TimeoutExpired:
                process.send_signal(signal.SIGKILL)
                process.wait()
                tally[command]["kills"] += 1
                kills += 1
            now = snapshot(out)
            if now is None:
                state = "absent"
            elif not difference(now, reference[command]):
                state = "new"
            elif not difference(now, old_reference[command]):
                state = "old"
            else:
                state = "mixed (%s)" % mixture(now, reference[command], old_reference[command])
                shutil.copytree(out, work / "failed" / ("%d_%s" % (k + 1, command)))
            allowed = ("new", "old") if with_old else ("new", "absent")
            what = "kill %d: %s at %.2f s%s" % (k + 1, command, delay,
                                                 " over an older folder" if with_old else "")
            if state not in allowed:
                failures.append("%s: output %s" % (what, state))
            else:
                tally[command][state] += 1
            # The rerun must recover: succeed, match, and leave no staging folder behind.
            try:
                runner.run(runner.argv(command, out))
                problem = difference(snapshot(out), reference[command])
                if problem:
                    failures.append("%s: the rerun's output differs: %s" % (what, problem))
                leftovers = [p.name for p in out.parent.iterdir() if p.name != out.name]
                if leftovers:
                    failures.append("%s: the rerun left %s" % (what, ", ".join(leftovers)))
            except RuntimeError as e:
                failures.append("%s: the rerun failed: %s" % (what, e))

        print("\n%-9s %5s %9s %6s %4s %4s" % ("command", "kills", "finished", "absent", "old",
                                              "new"))
        for command in commands:
            t = tally[command]
            print("%-9s %5d %9d %6d %4d %4d" % (command, t["kills"], t["finished"], t["absent"],
                                                t["old"], t["new"]))
        print("\n%d kills in %d runs (seed %d), %d failures" % (kills, k + 1, args.seed,
                                                             len(failures)))
        for failure in failures:
            print("FAIL " + failure)
    except RuntimeError as e:
        print("error: %s" % e, file=sys.stderr)
        return 1
    finally:
        if not args.keep and not args.work:
            shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
