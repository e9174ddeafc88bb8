#!/usr/bin/python3
"""Plots of one rvdsim Monte Carlo campaign folder (docs/montecarlo.md).

Usage: plot_campaign.py CAMPAIGN_DIR

Reads campaign.json and runs/*/trajectory.csv (numpy and matplotlib from
Debian, nothing else). trajectory.png: the bundle of true relative
trajectories, V-bar/R-bar and V-bar/H-bar, whole mission and final approach
(thesis Figs. 4.28-4.29).
propellant.png: the propellant of every run as a histogram, docked and not
docked stacked (thesis Fig. 4.34). contact.png: the contact conditions of
every run against the docking envelope: lateral misalignment against lateral
speed, angular misalignment against angular rate, and the closing speed
(thesis Figs. 4.30-4.31 show the final approach; the envelope is ours).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(folder):
    with open(os.path.join(folder, "campaign.json")) as f:
        c = json.load(f)
    runs = c["runs"]
    title = "%s: %d of %d runs docked" % (c["campaign"], c["docked"], c["runs_finished"])

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ok = [r["propellant_kg"] for r in runs if r["docked"] and "propellant_kg" in r]
    bad = [r["propellant_kg"] for r in runs if not r["docked"] and "propellant_kg" in r]
    both = ok + bad
    if both:
        lo, hi = min(both), max(both)
        if hi - lo < 1e-6:
            lo, hi = lo - 0.5, hi + 0.5
        bins = np.linspace(lo, hi, 31)
        ax.hist([ok, bad], bins=bins, stacked=True, color=["tab:blue", "tab:red"],
                label=["docked (%d)" % len(ok), "not docked (%d)" % len(bad)])
        ax.legend()
    ax.set_xlabel("propellant [kg]")
    ax.set_ylabel("runs")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "propellant.png"), dpi=110)
    plt.close(fig)

    env = c["contact"].get("envelope") or {}
    touched = [r for r in runs if "closing_speed_mps" in r]
    colour = ["tab:blue" if r["docked"] else "tab:red" for r in touched]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.5))

    def box(ax, xmax, ymax):
        if xmax is not None and ymax is not None:
            ax.plot([0, xmax, xmax], [ymax, ymax, 0], "k--", lw=1, label="envelope")
            ax.set_xlim(0, 1.2 * max(xmax, ax.get_xlim()[1]))
            ax.set_ylim(0, 1.2 * max(ymax, ax.get_ylim()[1]))
            ax.legend(loc="upper right")

    a = axes[0]
    a.scatter([r["lateral_misalignment_m"] for r in touched],
              [r["lateral_speed_mps"] for r in touched], c=colour, s=12)
    a.set_xlabel("lateral misalignment [m]")
    a.set_ylabel("lateral speed [m/s]")
    box(a, env.get("max_lateral_misalignment_m"), env.get("max_lateral_speed_mps"))
    a = axes[1]
    a.scatter([r["angular_misalignment_deg"] for r in touched],
              [r["angular_rate_deg_s"] for r in touched], c=colour, s=12)
    a.set_xlabel("angular misalignment [deg]")
    a.set_ylabel("angular rate [deg/s]")
    box(a, env.get("max_angular_misalignment_deg"), env.get("max_angular_rate_deg_s"))
    a = axes[2]
    closing = [r["closing_speed_mps"] for r in touched]
    if closing:
        top = max(max(closing), env.get("max_closing_speed_mps", 0.0)) * 1.1
        a.hist(closing, bins=np.linspace(0.0, top, 56), color="tab:blue")
    for key in ("min_closing_speed_mps", "max_closing_speed_mps"):
        if key in env:
            a.axvline(env[key], color="k", ls="--", lw=1)
    a.set_xlabel("closing speed [m/s] (envelope dashed)")
    a.set_ylabel("runs")
    fig.suptitle("%s; contact conditions of %d runs" % (title, len(touched)))
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "contact.png"), dpi=110)
    plt.close(fig)

    trajectories(folder, runs, title)


def read_trajectory(path):
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError):
        return None
    return data if data.size else None


def trajectories(folder, runs, title):
    """trajectory.png: every run's V-bar/R-bar and V-bar/H-bar path (thesis
    Figs. 4.28-4.29) and the final approach, from runs/*/trajectory.csv."""
    tracks = []
    for r in runs:
        t = read_trajectory(os.path.join(folder, "runs", "%06d" % r["run"], "trajectory.csv"))
        if t is not None:
            tracks.append((r, t))
    if not tracks:
        return
    fig, axes = plt.subplots(2, 2, figsize=(13, 9))
    for r, t in tracks:
        colour = "tab:blue" if r["docked"] else "tab:red"
        x, y, z = t[:, 1], t[:, 2], t[:, 3]
        axes[0][0].plot(x / 1000, z / 1000, color=colour, lw=0.6, alpha=0.5)
        axes[0][1].plot(x / 1000, y, color=colour, lw=0.6, alpha=0.5)
        near = np.abs(x) < 600
        axes[1][0].plot(x[near], z[near], color=colour, lw=0.6, alpha=0.5)
        axes[1][1].plot(x[near], y[near], color=colour, lw=0.6, alpha=0.5)
    labels = [("V-bar [km]", "R-bar [km] (towards Earth, down)"),
              ("V-bar [km]", "H-bar [m]"),
              ("V-bar [m]", "R-bar [m]"),
              ("V-bar [m]", "H-bar [m]")]
    names = ["whole mission", "whole mission", "final approach (last 600 m)",
             "final approach (last 600 m)"]
    for ax, (xl, yl), name in zip([a for row in axes for a in row], labels, names):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(name)
        ax.grid(True, alpha=0.3)
    axes[0][0].invert_yaxis()
    axes[1][0].invert_yaxis()
    fig.suptitle("%s; true relative trajectories (blue docked, red not)" % title)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "trajectory.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
