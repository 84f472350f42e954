#!/usr/bin/python3
"""Plots one batch-simulator run like the paper's figures (Zhang & Noguchi 2016, Fig. 5-14).

usage: plot_run.py RUN_DIR [--title TITLE]
Reads RUN_DIR/timeseries.csv and RUN_DIR/metrics.json (written by tractor_coop_batch) and writes
RUN_DIR/distance.png (robot and zone distance over time), RUN_DIR/velocity.png (both velocities over
time, km/h) and RUN_DIR/trajectory.png (both trajectories over the field).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402


def read_columns(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = {name: [] for name in header}
        for row in reader:
            for name, value in zip(header, row):
                cols[name].append(float(value) if value != "nan" else math.nan)
    return cols


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--title", default=None)
    args = parser.parse_args()
    csv_path = os.path.join(args.run_dir, "timeseries.csv")
    json_path = os.path.join(args.run_dir, "metrics.json")
    if not os.path.isfile(csv_path) or not os.path.isfile(json_path):
        sys.exit(f"plot_run.py: {args.run_dir} lacks timeseries.csv or metrics.json")
    cols = read_columns(csv_path)
    with open(json_path) as f:
        metrics = json.load(f)
    title = args.title or metrics.get("scenario", "")
    t = cols["t"]
    two = "rt2_x" in cols

    if two:
        fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
        axes[0].plot(t, cols["antenna_distance"], color="k", lw=0.8)
        axes[0].set_ylabel("robot distance [m]")
        axes[0].set_title(f"{title}: min {metrics['min_antenna_distance']:.2f} m "
                          f"at {metrics['min_antenna_distance_time']:.0f} s")
        axes[1].plot(t, cols["zone_distance"], color="k", lw=0.8, label=metrics["safety_model"] + " zones")
        if metrics["safety_model"] != "rectangle":
            axes[1].plot(t, cols["rect_distance"], color="0.6", lw=0.6, label="rectangle zones")
        limit = metrics.get("zone_limit")
        if limit is not None:
            axes[1].axhline(limit, color="r", lw=0.6, ls="--", label=f"limit {limit:g} m")
        axes[1].set_ylabel("zone distance [m]")
        axes[1].set_xlabel("time [s]")
        axes[1].set_ylim(bottom=min(-0.5, min(v for v in cols["zone_distance"] if not math.isnan(v)) - 0.2),
                         top=15)
        axes[1].legend(loc="upper right", fontsize=8)
        axes[1].set_title(f"min zone distance {metrics['min_zone_distance']:.2f} m "
                          f"at {metrics['min_zone_distance_time']:.0f} s", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(args.run_dir, "distance.png"), dpi=110)
        plt.close(fig)

    ids = ["rt1", "rt2"] if two else ["rt1"]
    colors = {"rt1": "r", "rt2": "b"}
    fig, axes = plt.subplots(len(ids), 1, figsize=(9, 2.6 * len(ids) + 0.6), sharex=True, squeeze=False)
    for ax, tid in zip(axes[:, 0], ids):
        ax.plot(t, cols[f"{tid}_v_kmh"], color=colors[tid], lw=0.8)
        wait = next(m for m in metrics["tractors"] if m["id"] == tid)["mean_wait_per_turn"]
        ax.set_ylabel(f"velocity of {tid.upper()} [km/h]")
        ax.set_title(f"{tid.upper()}: mean wait per turn {wait:.1f} s", fontsize=9)
        ax.axhline(0, color="0.7", lw=0.5)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(args.run_dir, "velocity.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 5))
    for tid in ids:
        ax.plot(cols[f"{tid}_x"], cols[f"{tid}_y"], color=colors[tid], lw=0.7, label=tid.upper())
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"{title}: trajectories")
    fig.tight_layout()
    fig.savefig(os.path.join(args.run_dir, "trajectory.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
