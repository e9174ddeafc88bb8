#!/usr/bin/python3
"""Plots of an `rvdsim compare` folder (thesis Figs. 4.13-4.18).

usage: plot_compare.py DIR LAW [LAW ...]

Reads DIR/<LAW>/truth.csv and DIR/<LAW>/gnc.csv of each law and writes
DIR/compare_trajectory.png (V-bar/R-bar plane, whole mission and inside
600 m), DIR/compare_approach.png (the final approach: R-bar and H-bar offsets
against V-bar inside 550 m, with the truth's safety corridor inside 30 m),
DIR/compare_force.png (guidance force against V-bar distance) and
DIR/compare_propellant.png (propellant against time).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding=None)


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    folder, laws = sys.argv[1], sys.argv[2:]
    runs = []
    for law in laws:
        truth = load(os.path.join(folder, law, "truth.csv"))
        gnc = load(os.path.join(folder, law, "gnc.csv"))
        runs.append((law, truth, gnc))

    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(13, 5))
    for law, t, _ in runs:
        for a in (ax, zoom):
            a.plot(t["r_CT_H_x_m"], t["r_CT_H_z_m"], label=law, lw=1)
    for a, title in ((ax, "whole mission"), (zoom, "inside 600 m")):
        a.set_xlabel("V-bar x [m]")
        a.set_ylabel("R-bar z [m] (towards Earth)")
        a.invert_yaxis()
        a.grid(True)
        a.set_title(title)
    zoom.set_xlim(-650, 50)
    zoom.set_ylim(150, -150)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "compare_trajectory.png"), dpi=110)
    plt.close(fig)

    # The final approach on a lateral scale: the offsets that decide the
    # contact conditions, against the safety corridor (config/nominal.yaml:
    # 0.5 m + 10 deg inside 30 m of the port, about x = -3.5 m for the
    # chaser's centre of mass).
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    axial = np.linspace(0.0, 30.0, 50)
    edge = 0.5 + axial * np.tan(np.radians(10.0))
    for a, col, name in ((axes[0], "r_CT_H_z_m", "R-bar z [m]"), (axes[1], "r_CT_H_y_m", "H-bar y [m]")):
        for law, t, _ in runs:
            near = t["r_CT_H_x_m"] > -550.0
            a.plot(t["r_CT_H_x_m"][near], t[col][near], label=law, lw=1)
        a.plot(-3.5 - axial, edge, "k--", lw=0.8)
        a.plot(-3.5 - axial, -edge, "k--", lw=0.8, label="safety corridor")
        a.set_ylabel(name)
        a.set_ylim(-3.0, 3.0)
        a.grid(True)
    axes[0].invert_yaxis()
    axes[0].legend(fontsize=8)
    axes[1].set_xlabel("V-bar x [m]")
    axes[0].set_title("final approach")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "compare_approach.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 5))
    for law, _, g in runs:
        a = np.vstack([g["accel_cmd_H_x_mps2"], g["accel_cmd_H_y_mps2"], g["accel_cmd_H_z_mps2"]])
        force = np.linalg.norm(a, axis=0) * g["mass_est_kg"]
        ax.plot(g["r_est_H_x_m"], force, label=law, lw=0.8)
    ax.set_xlabel("V-bar x [m]")
    ax.set_ylabel("guidance force |m a| [N]")
    ax.set_yscale("symlog", linthresh=1e-2)
    ax.grid(True)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "compare_force.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 5))
    for law, t, _ in runs:
        ax.plot(t["time_s"], t["propellant_kg"], label=law)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("propellant used [kg]")
    ax.grid(True)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "compare_propellant.png"), dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
