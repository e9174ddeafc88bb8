#!/usr/bin/python3
"""Navigation plots of an rvdsim run folder (filter navigation).

Usage: plot_nav.py RUN_DIR

Reads truth.csv and nav.csv (logged on the same rows) and writes
  nav_trajectory.png  estimated against true trajectory in the V-bar/R-bar
                      plane, whole mission and the last 600 m
  nav_errors.png      relative position and velocity error per Hill axis and
                      attitude error, each with the filter's 3-sigma bound
A run without nav.csv (ideal navigation) is skipped with a message.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")


def quat_angle_deg(qa, qb):
    """Angle of qa^-1 qb for arrays of scalar-first quaternions (N x 4)."""
    dot = np.abs(np.sum(qa * qb, axis=1))
    return np.degrees(2.0 * np.arccos(np.clip(dot, 0.0, 1.0)))


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    run = sys.argv[1]
    nav_path = os.path.join(run, "nav.csv")
    if not os.path.exists(nav_path):
        print("plot_nav: no nav.csv in %s (ideal navigation): nothing to plot" % run)
        return 0
    truth = read(os.path.join(run, "truth.csv"))
    nav = read(nav_path)
    n = min(len(truth), len(nav))
    truth, nav = truth[:n], nav[:n]
    valid = nav["valid"] > 0.5
    t = truth["time_s"]

    # Trajectory: estimate against truth, V-bar (x) against R-bar (z, up = -z).
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    for ax, last in ((axes[0], None), (axes[1], 600.0)):
        sel = valid.copy()
        if last is not None:
            sel &= np.hypot(truth["r_CT_H_x_m"], truth["r_CT_H_z_m"]) < last
        ax.plot(truth["r_CT_H_x_m"][sel], truth["r_CT_H_z_m"][sel], "k-", lw=1.5, label="true")
        ax.plot(nav["r_est_H_x_m"][sel], nav["r_est_H_z_m"][sel], "r--", lw=1.0, label="estimated")
        ax.set_xlabel("V-bar x [m]")
        ax.set_ylabel("R-bar z [m]")
        ax.invert_yaxis()
        ax.grid(True, alpha=0.3)
        ax.legend()
        ax.set_title("whole mission" if last is None else "inside %.0f m" % last)
    fig.suptitle("Relative trajectory: true and estimated (Hill frame)")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "nav_trajectory.png"), dpi=110)
    plt.close(fig)

    # Errors with 3-sigma bounds.
    fig, axes = plt.subplots(3, 3, figsize=(15, 10))
    axis_names = ("x (V-bar)", "y (H-bar)", "z (R-bar)")
    for i, a in enumerate("xyz"):
        for row, (est, tru, sig, unit) in enumerate(
            (
                ("r_est_H_%s_m" % a, "r_CT_H_%s_m" % a, "sigma_r_H_%s_m" % a, "m"),
                ("v_est_H_%s_mps" % a, "v_CT_H_%s_mps" % a, "sigma_v_H_%s_mps" % a, "m/s"),
            )
        ):
            ax = axes[row][i]
            err = nav[est] - truth[tru]
            ax.plot(t[valid], err[valid], "b-", lw=0.7, label="error")
            ax.plot(t[valid], 3 * nav[sig][valid], "r-", lw=0.7, label="+-3 sigma")
            ax.plot(t[valid], -3 * nav[sig][valid], "r-", lw=0.7)
            ax.set_ylabel("%s error [%s]" % ("position" if row == 0 else "velocity", unit))
            ax.set_title(axis_names[i])
            ax.set_yscale("symlog", linthresh=0.01 if row == 0 else 1e-4)
            ax.grid(True, alpha=0.3)
    q_true = np.column_stack([truth["q_HB_%s" % c] for c in "wxyz"])
    q_est = np.column_stack([nav["q_HB_est_%s" % c] for c in "wxyz"])
    att = quat_angle_deg(q_true, q_est)
    sig_att = np.degrees(
        np.sqrt(sum(nav["sigma_attitude_B_%s_rad" % a] ** 2 for a in "xyz"))
    )
    ax = axes[2][0]
    ax.semilogy(t[valid], np.maximum(att[valid], 1e-6), "b-", lw=0.7, label="error")
    ax.semilogy(t[valid], 3 * sig_att[valid], "r-", lw=0.7, label="3 sigma (rss)")
    ax.set_ylabel("attitude error [deg]")
    ax.set_xlabel("time [s]")
    ax.legend()
    ax.grid(True, alpha=0.3)
    ax = axes[2][1]
    rng = np.sqrt(truth["r_CT_H_x_m"] ** 2 + truth["r_CT_H_y_m"] ** 2 + truth["r_CT_H_z_m"] ** 2)
    pos_err = np.sqrt(
        sum((nav["r_est_H_%s_m" % a] - truth["r_CT_H_%s_m" % a]) ** 2 for a in "xyz")
    )
    ax.loglog(rng[valid], np.maximum(pos_err[valid], 1e-4), "b.", ms=1)
    ax.set_xlabel("range [m]")
    ax.set_ylabel("position error [m]")
    ax.invert_xaxis()
    ax.grid(True, alpha=0.3, which="both")
    ax = axes[2][2]
    for col, label in (("relative_nis", "relative (3 dof)"), ("orbit_nis", "orbit (6 dof)")):
        ax.semilogy(t[valid], np.maximum(nav[col][valid], 1e-3), lw=0.5, label=label)
    ax.set_ylabel("latest NIS")
    ax.set_xlabel("time [s]")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.suptitle("Navigation error (estimate - truth) and the filter's 3-sigma")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "nav_errors.png"), dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
