#!/usr/bin/env python3
"""Compare two trees of rvdsim run folders byte for byte.

JSON files are compared after removing the wall-clock keys (any key that
ends in wall_time_s, and runs_per_hour); every other file must have the same
bytes. Prints each difference; exit 0 when the trees are the same, 1 when
not, 2 on bad arguments.
"""
import json
import os
import sys

WALL_CLOCK_KEYS = ("wall_time_s", "runs_per_hour")


def strip_wall_clock(value):
    if isinstance(value, dict):
        return {k: strip_wall_clock(v) for k, v in value.items()
                if not k.endswith(WALL_CLOCK_KEYS)}
    if isinstance(value, list):
        return [strip_wall_clock(v) for v in value]
    return value


def files_under(top):
    found = set()
    for folder, _, names in os.walk(top):
        for name in names:
            found.add(os.path.relpath(os.path.join(folder, name), top))
    return found


def same_file(a, b):
    if a.endswith(".json"):
        try:
            with open(a) as fa, open(b) as fb:
                return strip_wall_clock(json.load(fa)) == strip_wall_clock(json.load(fb))
        except ValueError:
            pass
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def main(argv):
    if len(argv) != 3 or not all(os.path.isdir(p) for p in argv[1:]):
        print("usage: same_outputs.py OLD_DIR NEW_DIR", file=sys.stderr)
        return 2
    old, new = argv[1], argv[2]
    old_files, new_files = files_under(old), files_under(new)
    problems = [f"only in {old}: {f}" for f in sorted(old_files - new_files)]
    problems += [f"only in {new}: {f}" for f in sorted(new_files - old_files)]
    common = sorted(old_files & new_files)
    problems += [f"differs: {f}" for f in common
                 if not same_file(os.path.join(old, f), os.path.join(new, f))]
    for line in problems:
        print(line)
    print(f"{len(common)} files compared, {len(problems)} differences")
    return 0 if not problems else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
