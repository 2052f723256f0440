"""The DQN of dqn.py against the thesis's QLCS on approach_goal, over many seeds, with the same
robot experience: for each seed, the QLCS's run of the plan's trials (dqlcs.run) and the DQN's
as many trials over NUM_ENVS robots (dqn.learn), each scored with dqlcs.metrics (the columns of
`dqlcs sweep`'s seeds.csv) and each metric compared over the seeds with dqlcs.compare_samples
(Mann-Whitney, Vargha-Delaney A12 with its bootstrap interval); uniform random actions beside
them as the baseline. Writes summary.md (Markdown) and curves.svg (median cycles per trial over
the seeds) into --out; docs/results.md's "A deep Q-network" is its output at --seeds 1-1000.

    PYTHONPATH=build/release/python /usr/bin/python3 docs/examples/python/dqn_vs_qlcs.py --seeds 1-1000 --out DIR [--jobs 2]
"""
import argparse
import multiprocessing
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dqlcs  # noqa: E402
import dqn  # noqa: E402

SCENARIO = "approach_goal"
# The metrics compared: (seeds.csv column, what it is, its unit).
METRICS = [("main.last20", "mean cycles of the last 20 trials", "cycles"),
           ("run.criterion_trials", "trials until the running mean of 10 first falls to 15 cycles", "trials"),
           ("run.cycles", "cycles of all the trials: the robot's decisions to learn", "cycles"),
           ("run.sim_s", "simulated time of all the trials: the robot's time to learn", "s"),
           ("run.goal_rate", "trials that reached the goal", "share")]


def seeds_of(text):
    """'1-300' or '1,5,9' as a list of seeds, each once."""
    out = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi or lo) + 1))
    if not out or len(set(out)) != len(out):
        sys.exit(f"dqn_vs_qlcs: error: --seeds {text}: give each seed once, e.g. 1-300")
    return out


def one_seed(job):
    """(seed, {learner: (metrics, cycles per trial)}) of one seed."""
    seed, trials, num_envs = job
    qlcs = [(int(t.cycles), t.outcome, int(t.sim_time_ns), float(t.cost))
            for t in dqlcs.run(SCENARIO, seed=seed, trials=trials)]
    runs = {"DQN": dqn.learn(seed, trials, num_envs), "QLCS": qlcs,
            "random": dqn.random_policy(seed, trials, num_envs)}
    return seed, {k: (dqlcs.metrics(v, SCENARIO), [t[0] for t in v]) for k, v in runs.items()}


def text_of(x, unit):
    if np.isinf(x):
        return "never"
    return f"{x:.2f}" if unit != "share" else f"{x:.3f}"


def curves_svg(curves, trials):
    """Median cycles per trial over the seeds, a line a learner: a plain SVG."""
    w, h, left, bottom, top, right = 640, 360, 56, 40, 16, 120
    top_y = max(max(c) for c in curves.values())
    sx = (w - left - right) / max(1, trials - 1)
    sy = (h - top - bottom) / top_y
    colours = {"DQN": "#c0392b", "QLCS": "#2c5aa0", "random": "#888888"}
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" '
           'font-family="sans-serif" font-size="12">', f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<line x1="{left}" y1="{h - bottom}" x2="{w - right}" y2="{h - bottom}" stroke="black"/>',
           f'<line x1="{left}" y1="{top}" x2="{left}" y2="{h - bottom}" stroke="black"/>',
           f'<text x="{(left + w - right) / 2:.0f}" y="{h - 8}" text-anchor="middle">trial</text>',
           f'<text x="14" y="{(top + h - bottom) / 2:.0f}" transform="rotate(-90 14 {(top + h - bottom) / 2:.0f})" '
           'text-anchor="middle">median cycles over the seeds</text>']
    for t in range(0, trials + 1, max(1, trials // 5)):
        x = left + max(0, t - 1) * sx
        out.append(f'<text x="{x:.1f}" y="{h - bottom + 16}" text-anchor="middle">{max(1, t)}</text>')
    for v in np.linspace(0, top_y, 5):
        y = h - bottom - v * sy
        out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{v:.0f}</text>')
    for k, (name, c) in enumerate(curves.items()):
        points = " ".join(f"{left + i * sx:.1f},{h - bottom - v * sy:.1f}" for i, v in enumerate(c))
        out.append(f'<polyline fill="none" stroke="{colours[name]}" stroke-width="1.5" points="{points}"/>')
        out.append(f'<text x="{w - right + 8}" y="{top + 16 + 18 * k}" fill="{colours[name]}">{name}</text>')
    out.append("</svg>\n")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", required=True, help="e.g. 1-300")
    ap.add_argument("--out", required=True, help="folder for summary.md and curves.svg")
    ap.add_argument("--trials", type=int, default=100, help="trials a seed, each learner (default: the plan's 100)")
    ap.add_argument("--num-envs", type=int, default=4, help="the DQN's robots (default 4)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="processes (no result depends on it)")
    a = ap.parse_args()
    seeds = seeds_of(a.seeds)
    jobs = [(s, a.trials, a.num_envs) for s in seeds]
    if a.jobs > 1:
        with multiprocessing.get_context("fork").Pool(a.jobs) as pool:
            results = dict(pool.map(one_seed, jobs, chunksize=1))
    else:
        results = dict(map(one_seed, jobs))
    learners = ["DQN", "QLCS", "random"]
    values = {k: {m: [results[s][k][0][m] for s in seeds] for m, _, _ in METRICS} for k in learners}
    lines = [f"`{SCENARIO}`, seeds {a.seeds} ({len(seeds)} seeds), {a.trials} trials each learner a seed; the DQN's "
             f"trials over {a.num_envs} robots stepped together by `dqlcs.VectorEnv`, the QLCS's on one robot as "
             "`dqlcs run` runs it. Median [IQR] over the seeds; p: two-sided Mann-Whitney of the DQN against the "
             "QLCS; A12: P(DQN > QLCS) + P(=)/2 with its 95% bootstrap interval (below 0.5: the DQN's values are "
             "the smaller).", "",
             "| metric | DQN | QLCS | random actions | p (DQN vs QLCS) | A12 [95% CI] |", "|---|---|---|---|---|---|"]
    for m, meaning, unit in METRICS:
        c = dqlcs.compare_samples(values["DQN"][m], values["QLCS"][m], seed=1)
        cells = []
        for k in learners:
            x = np.asarray(values[k][m], dtype=float)
            # "never" (inf) ranks above every number; quantiles between two of them are "never" too.
            q1, med, q3 = (np.inf if v >= 1e300 else v for v in np.quantile(np.where(np.isinf(x), 1e300, x),
                                                                             [0.25, 0.5, 0.75]))
            cells.append(f"{text_of(med, unit)} [{text_of(q1, unit)}-{text_of(q3, unit)}]")
        lo, hi = c["a12_ci"]
        lines.append(f"| {meaning} (`{m}`, {unit}) | {' | '.join(cells)} | {c['p']:.2g} | "
                     f"{c['a12']:.3f} [{lo:.3f}-{hi:.3f}] {c['magnitude']} |")
    never = {k: sum(np.isinf(values[k]["run.criterion_trials"])) for k in learners}
    lines += ["", "Seeds whose learner never reached the criterion: " +
              ", ".join(f"{k} {never[k]}" for k in learners) + "."]
    summary = "\n".join(lines) + "\n"
    curves = {k: [float(np.median([results[s][k][1][t] for s in seeds])) for t in range(a.trials)] for k in learners}
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "summary.md"), "w", encoding="utf-8") as f:
        f.write(summary)
    with open(os.path.join(a.out, "curves.svg"), "w", encoding="utf-8") as f:
        f.write(curves_svg(curves, a.trials))
    print(summary, end="")


if __name__ == "__main__":
    main()
