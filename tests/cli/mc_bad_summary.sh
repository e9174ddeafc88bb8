#!/usr/bin/env bash
# A campaign run folder whose summary.json is not a run summary (the wrong
# JSON type): resuming the campaign stops with exit 1 and one line naming
# the file and the remedy; after the remedy (re-run it with --run 0) the
# campaign aggregates again.
#   mc_bad_summary.sh EXPECT RVDSIM CAMPAIGN
set -eu
expect=$1 rvdsim=$2 campaign=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
short=(--runs 1 -o "$dir/mc" --set sim.duration_s=2 --quiet --no-plot)
timeout 120 "$rvdsim" mc "$campaign" "${short[@]}" >/dev/null
summary="$dir/mc/runs/000000/summary.json"
for bad in '[]' '"x"' '{"docked": "yes", "end_reason": "contact"}'; do
  printf '%s\n' "$bad" >"$summary"
  "$expect" 1 "^rvdsim: error: $summary: not a run summary: .*; delete the run folder $dir/mc/runs/000000 \\(the same command then flies it again\\) or re-run it with --run 0$" -- \
    "$rvdsim" mc "$campaign" "${short[@]}"
done
timeout 120 "$rvdsim" mc "$campaign" "${short[@]}" --run 0 >/dev/null
grep -q '"runs_finished": 1' "$dir/mc/campaign.json"
echo "ok: a wrong summary.json is named with its remedy; --run 0 repairs it"
