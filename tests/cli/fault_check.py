#!/usr/bin/python3
"""The checker of tests/cli/fault_tolerance.sh (standard library only).

    fault_check.py try RESULTS --name N --input TEXT --expect CODES --code RC
                   --stderr FILE [--folder DIR]... [options]
        checks one try, prints its row and appends it to RESULTS (JSON lines)
    fault_check.py table RESULTS
        prints the table of every try (input | expected | got | verdict) and
        exits 1 when any try failed

What every try must show (the contract of issue 14):
  - no crash: no exit code of a crash signal (SIGSEGV, SIGABRT, SIGBUS,
    SIGFPE, SIGILL), no sanitizer report, no time-out of the try's bound
    (a hang) unless the try expects one;
  - the documented exit code, and for an error one stderr line;
  - every CSV ends with a whole line, every line has the header's field
    count and every field parses as a finite number (text columns: a word);
  - events.log holds whole lines, each "<time> <text>", and its last time is
    at most summary.json's sim_time_s;
  - summary.json parses, its end_reason is one of the documented list, an
    abnormal end (interrupted, io_error, error) carries "error" right after
    end_reason and a normal one none; after SIGKILL there is no summary.json
    unless the run had finished before the signal.
"""

import argparse
import json
import math
import os
import re
import sys

NORMAL_ENDS = {
    "contact", "contact outside envelope", "timeout", "propellant exhausted",
    "safety: range above safety.max_range_m", "safety: outside the approach corridor",
}
ABNORMAL_ENDS = {"interrupted", "io_error", "error"}
CAMPAIGN_ENDS = {"invalid scenario"}
# Exit codes that only a crash gives: 128 + SIGILL, SIGABRT, SIGBUS, SIGFPE, SIGSEGV.
CRASH_CODES = {132: "SIGILL", 134: "SIGABRT", 135: "SIGBUS", 136: "SIGFPE", 139: "SIGSEGV"}
SIGNAL_CODES = {129: "interrupted", 130: "interrupted", 143: "interrupted"}
# The CSV columns that hold a word, not a number.
TEXT_COLUMNS = {"phase", "relative_source"}
WORD = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
EVENT_LINE = re.compile(r"^ *(-?[0-9]+\.[0-9]+) (.+)$")


class Try:
    def __init__(self):
        self.problems = []
        self.notes = []

    def fail(self, text):
        self.problems.append(text)


def check_csv(t, path, name):
    data = open(path, "rb").read()
    if not data:
        t.fail("%s is empty" % name)
        return
    if not data.endswith(b"\n"):
        t.fail("%s ends mid-line" % name)
    lines = data.decode("utf-8", "replace").split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    header = lines[0].split(",")
    text_cols = {i for i, h in enumerate(header) if h in TEXT_COLUMNS}
    for n, line in enumerate(lines[1:], start=2):
        fields = line.split(",")
        if len(fields) != len(header):
            t.fail("%s line %d has %d fields, the header %d" % (name, n, len(fields), len(header)))
            return
        for i, f in enumerate(fields):
            if i in text_cols:
                if not WORD.match(f):
                    t.fail("%s line %d column %s: %r is not a word" % (name, n, header[i], f))
                    return
                continue
            try:
                v = float(f)
            except ValueError:
                t.fail("%s line %d column %s: %r is not a number" % (name, n, header[i], f))
                return
            if not math.isfinite(v):
                t.fail("%s line %d column %s: %s" % (name, n, header[i], f))
                return


def last_event_time(t, path, name):
    data = open(path, "rb").read()
    if not data:
        return None
    if not data.endswith(b"\n"):
        t.fail("%s ends mid-line" % name)
    last = None
    for n, line in enumerate(data.decode("utf-8", "replace").splitlines(), start=1):
        m = EVENT_LINE.match(line)
        if not m:
            t.fail("%s line %d is not '<time> <event>': %r" % (name, n, line[:80]))
            return last
        last = float(m.group(1))
    return last


def read_summary(t, path, name):
    text = open(path, "rb").read().decode("utf-8", "replace")
    try:
        pairs = json.loads(text, object_pairs_hook=lambda p: p)
    except ValueError as e:
        t.fail("%s does not parse (%s; %d bytes)" % (name, e, len(text)))
        return None
    if not isinstance(pairs, list):
        t.fail("%s is not a JSON object" % name)
        return None
    keys = [k for k, _ in pairs]
    summary = dict(pairs)
    reason = summary.get("end_reason")
    if reason not in NORMAL_ENDS | ABNORMAL_ENDS | CAMPAIGN_ENDS:
        t.fail("%s end_reason %r is not a documented one" % (name, reason))
    if reason in ABNORMAL_ENDS:
        i = keys.index("end_reason")
        if i + 1 >= len(keys) or keys[i + 1] != "error":
            t.fail("%s: end_reason %r without \"error\" right after it" % (name, reason))
    elif "error" in summary:
        t.fail("%s: \"error\" in a normal end (%r)" % (name, reason))
    if not isinstance(summary.get("sim_time_s"), (int, float)):
        t.fail("%s has no numeric sim_time_s" % name)
    return summary


def run_folders(folder):
    """The run folders under a folder: itself, or a campaign's runs/NNNNNN."""
    runs = os.path.join(folder, "runs")
    if os.path.isdir(runs):
        found = []
        for entry in sorted(os.listdir(runs)):
            path = os.path.join(runs, entry)
            if entry.startswith("."):
                continue  # a temporary folder of an unfinished run: it claims nothing
            if os.path.isdir(path):
                found.append(path)
        return found
    return [folder]


def check_run_folder(t, folder, label, a):
    """Returns the summary (or None) after checking the folder's files."""
    if not os.path.isdir(folder):
        return None
    for entry in sorted(os.listdir(folder)):
        if entry.endswith(".csv"):
            check_csv(t, os.path.join(folder, entry), label + entry)
    last = None
    events = os.path.join(folder, "events.log")
    if os.path.exists(events):
        last = last_event_time(t, events, label + "events.log")
    summary_path = os.path.join(folder, "summary.json")
    summary = None
    if os.path.exists(summary_path):
        summary = read_summary(t, summary_path, label + "summary.json")
        if summary and last is not None and isinstance(summary.get("sim_time_s"), (int, float)):
            if last > summary["sim_time_s"] + 1e-9:
                t.fail("%sevents.log ends at %.2f s, after sim_time_s %.2f s"
                       % (label, last, summary["sim_time_s"]))
    return summary


def check_try(a):
    t = Try()
    expected = set()
    for c in a.expect.split(","):
        expected.add(int(c))
    code = a.code
    stderr = open(a.stderr, "rb").read().decode("utf-8", "replace") if a.stderr else ""
    lines = [l for l in stderr.splitlines() if l.strip()]
    got = "exit %d" % code

    if code in CRASH_CODES:
        t.fail("crashed (%s)" % CRASH_CODES[code])
    if "Sanitizer" in stderr or "runtime error:" in stderr:
        t.fail("sanitizer report")
    if code == 124 and 124 not in expected:
        t.fail("hung: stopped by the try's time-out")
    if code not in expected:
        t.fail("exit %d, expected %s" % (code, a.expect))
    # An error is one line; a normal end, SIGKILL and a time-out say nothing more.
    if code not in (0, 124, 137) and code not in CRASH_CODES and len(lines) != 1:
        t.fail("%d stderr lines" % len(lines))
    for s in a.stderr_has:
        if s not in stderr:
            t.fail("stderr lacks %r" % s)
    for s in a.stderr_lacks:
        if s in stderr:
            t.fail("stderr has %r" % s)
    if a.max_stderr and len(stderr) > a.max_stderr:
        t.fail("stderr is %d characters (at most %d)" % (len(stderr), a.max_stderr))
    if lines:
        got += ": " + (lines[0] if len(lines[0]) <= 110 else lines[0][:107] + "...")
        if len(lines) > 1:
            got += " (+%d lines)" % (len(lines) - 1)

    reasons = []
    for folder in a.folder:
        for run in run_folders(folder):
            label = os.path.relpath(run, a.base) + "/" if a.base else run + "/"
            summary = check_run_folder(t, run, label, a)
            started = os.path.exists(os.path.join(run, "truth.csv")) or \
                os.path.exists(os.path.join(run, "trajectory.csv"))
            if summary is not None:
                reasons.append(summary.get("end_reason"))
            if a.killed and summary is not None and not a.finished_first and \
                    run == folder:
                t.fail("%ssummary.json after SIGKILL" % label)
            if run != folder:
                # A finished campaign run: its summary must be there.
                if summary is None:
                    t.fail("%s has no summary.json" % label)
                elif a.normal_runs and summary.get("end_reason") in ABNORMAL_ENDS:
                    t.fail("%s ended %r and was kept" % (label, summary.get("end_reason")))
                continue
            if code == 0 and summary is None and started and not a.no_summary_ok:
                t.fail("%sno summary.json after exit 0" % label)
            if code == 0 and summary and summary.get("end_reason") in ABNORMAL_ENDS:
                t.fail("%sexit 0 with end_reason %r" % (label, summary.get("end_reason")))
            if code in SIGNAL_CODES and started and (
                    summary is None or summary.get("end_reason") != "interrupted"):
                t.fail("%sexit %d without end_reason interrupted" % (label, code))
            if code == 1 and started and (summary is None or summary.get("end_reason") != "error"):
                t.fail("%sexit 1 without end_reason error" % label)
            if code == 4 and summary is not None and summary.get("end_reason") != "io_error":
                t.fail("%sexit 4 with end_reason %r" % (label, summary.get("end_reason")))
            if code == 2 and started:
                t.fail("%sexit 2 but the run was flown" % label)
    for f in a.csv:
        if os.path.exists(f):
            check_csv(t, f, os.path.relpath(f, a.base) if a.base else f)
    if code == 0:
        for f, pattern in a.grep:
            shown = os.path.relpath(f, a.base) if a.base else f
            if not os.path.exists(f):
                t.fail("%s missing" % shown)
            elif not any(re.search(pattern, l) for l in open(f, errors="replace")):
                t.fail("%s has no line matching /%s/" % (shown, pattern))
    for f in a.absent:
        if os.path.exists(f):
            t.fail("%s exists" % (os.path.relpath(f, a.base) if a.base else f))
    for f in a.present:
        if not os.path.exists(f):
            t.fail("%s missing" % (os.path.relpath(f, a.base) if a.base else f))
    if reasons:
        shown = sorted(set(str(r) for r in reasons))
        got += "; end_reason " + ", ".join(shown)
        if len(reasons) > 1:
            got += " (%d runs)" % len(reasons)
    elif a.folder:
        got += "; no summary.json"
    if a.note:
        got += " [" + a.note + "]"
    if a.seconds is not None:
        got += " (%.1f s)" % a.seconds
    return {"name": a.name, "input": a.input, "expected": a.expect_text or a.expect,
            "got": got, "ok": not t.problems, "problems": t.problems}


def print_row(r):
    print("%-4s %s | %s | %s" % ("ok" if r["ok"] else "FAIL", r["input"], r["expected"], r["got"]))
    for p in r["problems"]:
        print("       - " + p)
    sys.stdout.flush()


def table(results):
    rows = [json.loads(l) for l in open(results) if l.strip()]
    failed = [r for r in rows if not r["ok"]]
    print()
    print("| # | input | expected | got | verdict |")
    print("|---|---|---|---|---|")
    for i, r in enumerate(rows, start=1):
        verdict = "ok" if r["ok"] else "FAIL: " + "; ".join(r["problems"])
        cell = lambda s: s.replace("|", "\\|")
        print("| %d | %s | %s | %s | %s |" % (i, cell(r["input"]), cell(r["expected"]),
                                              cell(r["got"]), cell(verdict)))
    print()
    print("%d tries, %d ok, %d failed" % (len(rows), len(rows) - len(failed), len(failed)))
    return 1 if failed else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("try")
    p.add_argument("results")
    p.add_argument("--name", required=True)
    p.add_argument("--input", required=True, help="what the try does, for the table")
    p.add_argument("--expect", required=True, help="exit codes, comma-separated")
    p.add_argument("--expect-text", help="the expected column, when more than the codes")
    p.add_argument("--code", type=int, required=True)
    p.add_argument("--stderr")
    p.add_argument("--folder", action="append", default=[], help="a run or campaign folder")
    p.add_argument("--base", help="paths in messages relative to this")
    p.add_argument("--killed", action="store_true", help="SIGKILL was sent")
    p.add_argument("--finished-first", action="store_true",
                   help="the program had ended before the signal was sent")
    p.add_argument("--no-summary-ok", action="store_true",
                   help="exit 0 without summary.json is right (rvdgnc's own exit)")
    p.add_argument("--stderr-has", action="append", default=[])
    p.add_argument("--stderr-lacks", action="append", default=[])
    p.add_argument("--max-stderr", type=int, default=0)
    p.add_argument("--absent", action="append", default=[], help="a file that must not exist")
    p.add_argument("--present", action="append", default=[], help="a file that must exist")
    p.add_argument("--csv", action="append", default=[], help="a CSV file to check alone")
    p.add_argument("--grep", nargs=2, action="append", default=[], metavar=("FILE", "REGEX"),
                   help="after exit 0, FILE must have a line matching REGEX")
    p.add_argument("--normal-runs", action="store_true",
                   help="every campaign run ended normally (after a resume)")
    p.add_argument("--note", default="")
    p.add_argument("--seconds", type=float, help="how long the try took")
    q = sub.add_parser("table")
    q.add_argument("results")
    a = parser.parse_args()
    if a.command == "table":
        return table(a.results)
    r = check_try(a)
    with open(a.results, "a") as out:
        out.write(json.dumps(r) + "\n")
    print_row(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
