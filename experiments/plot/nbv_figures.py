#!/usr/bin/python3
"""Figures of a run (paper Fig. 2 and Fig. 3) or of a sweep (Fig. 4).

    nbv_figures.py run RUN_DIR        -> RUN_DIR/fig2.png, RUN_DIR/fig3.png
    nbv_figures.py sweep SWEEP_DIR    -> SWEEP_DIR/fig4_<planner>.png

Reads only the CSV/JSON a run writes (frames.csv, decisions.csv, summary.json,
decision_NNN.png). Uses Debian's python3-matplotlib: run it with /usr/bin/python3.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

POSE = ["x", "y", "z", "alpha", "beta", "gamma"]
POSE_LABEL = ["x (m)", "y (m)", "z (m)", "alpha (rad)", "beta (rad)", "gamma (rad)"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def value(row, key):
    text = row.get(key, "")
    return float(text) if text not in ("", None) else math.nan


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def unwrap(values):
    out, offset, prev = [], 0.0, None
    for v in values:
        if math.isnan(v):
            out.append(v)
            continue
        if prev is not None:
            offset -= 2 * math.pi * round((v + offset - prev) / (2 * math.pi))
        prev = v + offset
        out.append(prev)
    return out


def model_names(header):
    return [k[2:] for k in header if k.startswith("p_")]


def decision_times(decisions):
    seen, times = set(), []
    for d in decisions:
        if d["decision"] not in seen:
            seen.add(d["decision"])
            times.append(float(d["t"]))
    return times


def fig2(run_dir, frames, decisions, summary):
    names = model_names(frames[0].keys())
    true_model = summary.get("true_model") or summary.get("identified_model")
    t = [value(r, "t") for r in frames]
    fig, axes = plt.subplots(3, 3, figsize=(13, 9))
    for i, (key, label) in enumerate(zip(POSE, POSE_LABEL)):
        ax = axes[i // 3][i % 3]
        est = [value(r, f"{true_model}_{key}") for r in frames]
        # The paper's reference: the object pose as wheel odometry places it (ref_*);
        # recordings from before it existed have only the ground truth (true_*).
        ref_key = f"ref_{key}" if f"ref_{key}" in frames[0] else f"true_{key}"
        ref = [value(r, ref_key) for r in frames]
        if i >= 3:  # angles: plot continuously, not wrapped at +-pi
            ref = unwrap(ref)
            est = [e if math.isnan(e) or math.isnan(r) else r + wrap(e - r)
                   for e, r in zip(est, ref)] if not all(math.isnan(v) for v in ref) else unwrap(est)
        # The +-2 sigma band the filter itself reports (square roots of its covariance
        # diagonal): where the particle set has collapsed it is thinner than the line.
        sd = [value(r, f"{true_model}_sd_{key}") for r in frames]
        ax.fill_between(t, [e - 2 * s for e, s in zip(est, sd)],
                        [e + 2 * s for e, s in zip(est, sd)], color="b", alpha=0.25,
                        lw=0, label="filter +-2 sd")
        ax.plot(t, est, "b-", lw=1.2, label="estimate")
        if not all(math.isnan(v) for v in ref):
            ax.plot(t, ref, "r:", lw=1.5, label="reference (odometry)")
        ax.set_ylabel(label)
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
        if i == 0:
            ax.legend(fontsize=8)
    gs = axes[2][0].get_gridspec()
    for ax in axes[2]:
        ax.remove()
    ax = fig.add_subplot(gs[2, :])
    for name in names:
        style = "-" if name == true_model else "--"
        ax.plot(t, [value(r, f"p_{name}") for r in frames], style, lw=1.5,
                label=name + (" (true)" if name == summary.get("true_model") else ""))
    for td in decision_times(decisions):
        ax.axvline(td, color="k", ls=":", lw=0.8)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("P(M_i | D_1:k)")
    ax.legend(fontsize=8, ncol=len(names))
    ax.grid(alpha=0.3)
    fig.suptitle(f"Pose of {true_model} (estimate with the filter's +-2 sd band vs reference) "
                 f"and model probabilities; dotted lines: planning decisions")
    fig.tight_layout()
    out = os.path.join(run_dir, "fig2.png")
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def fig3(run_dir, frames, decisions, summary):
    by_decision = {}
    for d in decisions:
        by_decision.setdefault(int(d["decision"]), []).append(d)
    # The decision that matters: the first with gains (the information-gain planner).
    chosen = None
    for k in sorted(by_decision):
        if any(r["gain_bits"] != "" for r in by_decision[k]):
            chosen = k
            break
    if chosen is None:
        return None
    rows = by_decision[chosen]
    t_dec = float(rows[0]["t"])
    frame = min(frames, key=lambda r: abs(value(r, "t") - t_dec))
    xs = [value(r, "camera_x") for r in rows]
    ys = [value(r, "camera_y") for r in rows]
    gains = [value(r, "gain_bits") for r in rows]
    fig, (ax, axi) = plt.subplots(1, 2, figsize=(13, 6))
    radius = max(math.hypot(x, y) for x, y in zip(xs, ys))
    th = [2 * math.pi * i / 200 for i in range(201)]
    ax.plot([radius * math.cos(a) for a in th], [radius * math.sin(a) for a in th], "k-", lw=0.5)
    sc = ax.scatter(xs, ys, c=gains, cmap="viridis", s=80, zorder=3)
    # Gain as a radial bar outward from each candidate, like the paper's screenshot.
    gmax = max(g for g in gains if not math.isnan(g)) or 1.0
    for x, y, g in zip(xs, ys, gains):
        r = math.hypot(x, y) or 1.0
        s = 0.5 * radius * max(g, 0.0) / gmax
        ax.plot([x, x + s * x / r], [y, y + s * y / r], "-", color="tab:purple", lw=2)
    best = [r for r in rows if r["chosen"] == "1"]
    if best:
        ax.scatter([value(best[0], "camera_x")], [value(best[0], "camera_y")], marker="*",
                   s=300, c="red", zorder=4, label="chosen u*")
    angle = value(rows[0], "ring_angle")
    ax.scatter([radius * math.cos(angle)], [radius * math.sin(angle)], marker="s", s=120,
               c="orange", zorder=4, label="robot")
    tx, ty = value(frame, "true_x"), value(frame, "true_y")
    if not math.isnan(tx):
        ax.scatter([tx], [ty], marker="o", s=200, facecolors="none", edgecolors="k",
                   label="object")
        g = value(frame, "true_gamma")
        ax.arrow(tx, ty, 0.2 * math.cos(g), 0.2 * math.sin(g), head_width=0.04, color="k")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(sc, ax=ax, label="expected information gain (bits)")
    ax.set_title(f"Decision {chosen} at t = {t_dec:.1f} s: information gain around the ring")
    image = os.path.join(run_dir, f"decision_{chosen:03d}.png")
    if os.path.exists(image):
        axi.imshow(plt.imread(image))
        axi.set_title("camera view at the decision (left image)")
    axi.axis("off")
    fig.tight_layout()
    out = os.path.join(run_dir, "fig3.png")
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def run_figures(run_dir):
    frames = read_csv(os.path.join(run_dir, "frames.csv"))
    decisions = read_csv(os.path.join(run_dir, "decisions.csv"))
    summary_path = os.path.join(run_dir, "summary.json")
    summary = json.load(open(summary_path)) if os.path.exists(summary_path) else {}
    if not frames:
        print(f"nbv_figures: {run_dir}/frames.csv has no frames", file=sys.stderr)
        return 1
    for out in (fig2(run_dir, frames, decisions, summary),
                fig3(run_dir, frames, decisions, summary)):
        if out:
            print(out)
    return 0


def sweep_figures(sweep_dir):
    trials_dir = os.path.join(sweep_dir, "trials")
    by_planner = {}
    for name in sorted(os.listdir(trials_dir)):
        path = os.path.join(trials_dir, name)
        if not os.path.exists(os.path.join(path, "summary.json")):
            continue
        summary = json.load(open(os.path.join(path, "summary.json")))
        by_planner.setdefault(summary["planner"], []).append((summary, path))
    for planner, trials in sorted(by_planner.items()):
        truths = sorted({s["true_model"] for s, _ in trials})
        fig, axes = plt.subplots(1, len(truths), figsize=(4 * len(truths), 3.6), squeeze=False)
        for ax, truth in zip(axes[0], truths):
            for s, path in trials:
                if s["true_model"] != truth:
                    continue
                frames = read_csv(os.path.join(path, "frames.csv"))
                t = [value(r, "t") for r in frames]
                names = model_names(frames[0].keys())
                for k, name in enumerate(names):
                    ax.plot(t, [value(r, f"p_{name}") for r in frames],
                            "-" if name == truth else "--", lw=1.0 if name == truth else 0.6,
                            color=f"C{k}", alpha=0.8, label=name)
            ax.set_title(f"true model: {truth} *")
            ax.set_ylim(-0.02, 1.02)
            ax.set_xlabel("t (s)")
            ax.grid(alpha=0.3)
        axes[0][0].set_ylabel("P(M_i)")
        handles, labels = axes[0][0].get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        fig.legend(unique.values(), unique.keys(), loc="lower center", ncol=len(unique))
        fig.suptitle(f"Model probabilities over trials, planner: {planner}")
        fig.tight_layout(rect=(0, 0.08, 1, 1))
        out = os.path.join(sweep_dir, f"fig4_{planner}.png")
        fig.savefig(out, dpi=90)
        plt.close(fig)
        print(out)
    return 0


def main(argv):
    if len(argv) != 3 or argv[1] not in ("run", "sweep"):
        print(__doc__, file=sys.stderr)
        return 2
    return run_figures(argv[2]) if argv[1] == "run" else sweep_figures(argv[2])


if __name__ == "__main__":
    sys.exit(main(sys.argv))
