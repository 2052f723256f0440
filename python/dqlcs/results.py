"""The rest of the tool from Python: dqlcs.run, dqlcs.sweep and dqlcs.compare, in-process, their
results as numpy record arrays (pandas DataFrames with frame=True, where pandas is installed),
no file written unless asked (run's `out`)."""
import os

import numpy as np

from . import _dqlcs
from .env import checked_seed, load

TRIAL_FIELDS = [("trial", np.uint32), ("session", object), ("start", object), ("cycles", np.uint32),
                ("outcome", object), ("sim_time_s", np.float64), ("sim_time_ns", np.int64), ("cost", np.float64)]


def _scenario(scenario, overrides):
    if isinstance(scenario, _dqlcs.Scenario):
        if overrides:
            raise ValueError("overrides go with a scenario file, not with a loaded Scenario")
        return scenario
    return load(scenario, overrides)


def _seeds(seeds):
    """"1-30", "1,5,9", an int or an iterable of ints, as `--seeds` takes them: a set, each seed
    once (a repeated seed would count one run as several), each an integer (not a bool or a float)."""
    if isinstance(seeds, str):
        return _dqlcs.parse_seeds(seeds, "seeds")
    if isinstance(seeds, bool) or not isinstance(seeds, (int, np.integer)) and not hasattr(seeds, "__iter__"):
        raise ValueError(f"seeds {seeds!r} must be an integer, an iterable of integers or a text like '1-30'")
    listed = [seeds] if isinstance(seeds, (int, np.integer)) else list(seeds)
    if not listed:
        raise ValueError("seeds is empty: give one or more seeds, e.g. '1-30' or [1, 2, 3]")
    for s in listed:
        if isinstance(s, (bool, np.bool_)) or not isinstance(s, (int, np.integer)) or not 0 <= int(s) <= _dqlcs.MAX_SEED:
            raise ValueError(f"seeds: {s!r} is not a seed (an integer in [0, {_dqlcs.MAX_SEED}])")
    # The one reading of a seed list, the command line's: repeats named, as --seeds names them.
    return _dqlcs.parse_seeds(",".join(str(int(s)) for s in listed), "seeds")


def _trials(trials):
    if trials is None:
        return 0
    if not isinstance(trials, (int, np.integer)) or not 1 <= int(trials) <= 10_000_000:
        raise ValueError(f"trials {trials!r} must be an integer in [1, 10000000]")
    return int(trials)


def _jobs(jobs):
    """Threads, as --jobs takes them: an integer, at least 1 (the results do not depend on it)."""
    if isinstance(jobs, bool) or not isinstance(jobs, (int, np.integer)) or not 1 <= int(jobs) <= 65535:
        raise ValueError(f"jobs {jobs!r} must be an integer from 1 to 65535 (threads; no result depends on them)")
    return int(jobs)


def _out(out):
    """`out` as run takes it: None (no files), or a folder's path (str or os.PathLike)."""
    if out is None:
        return ""
    if not isinstance(out, (str, os.PathLike)):
        raise ValueError(f"out {out!r} must be a folder's path (a str or os.PathLike), or None for no files")
    text = os.fspath(out)
    if not isinstance(text, str) or "\0" in text or not text:
        raise ValueError(f"out {out!r}: give a folder's path" + (" (it holds a NUL character, which no path can)"
                                                                  if isinstance(text, str) and "\0" in text else ""))
    return text


def _frame(records, frame):
    if not frame:
        return records
    try:
        import pandas
    except ImportError as e:
        raise ImportError("frame=True needs pandas (Debian: python3-pandas); the record array needs numpy alone") from e
    return pandas.DataFrame.from_records(records)


def _trial_records(rows):
    return np.rec.fromrecords([(t, s, st, c, o, ns / 1e9, ns, cost) for t, s, st, c, o, ns, cost in rows],
                              dtype=TRIAL_FIELDS) if rows else np.rec.array(np.empty(0, dtype=TRIAL_FIELDS))


def run(scenario, seed=None, overrides=None, trials=None, out=None, frame=False):
    """Runs a scenario as `dqlcs run` does and returns its trials.csv as a record array (fields
    trial, session, start, cycles, outcome, sim_time_s, sim_time_ns, cost); for a group of robots
    a dict of them by robot name. With `out`, the files `dqlcs run --out` writes go there too."""
    seed = checked_seed(seed)
    sc = _scenario(scenario, overrides)
    robots = _dqlcs.run(sc, seed, _trials(trials), _out(out))
    if len(robots) == 1 and robots[0][0] == "":
        return _frame(_trial_records(robots[0][1]), frame)
    return {name: _frame(_trial_records(rows), frame) for name, rows in robots}


def _seed_records(name, columns, rows, seeds):
    dtype = [("seed", np.uint64)] + [(c, np.float64) for c in columns]
    return np.rec.fromrecords([(s, *r) for s, r in zip(seeds, rows)], dtype=dtype)


def _labels(loaded, labels):
    """The keys of a list of scenarios' results: `labels` (one a scenario, distinct), or the
    scenarios' names when those are distinct; two scenarios of one name (two overrides of one
    file) without labels are refused, for one key would hide the other's results."""
    names = [s.name for s in loaded]
    if labels is None:
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"two scenarios are named {twice[0]!r} (two overrides of one file?): give labels=[...], "
                             "one a scenario, to key their results apart")
        return names
    if isinstance(labels, str) or not hasattr(labels, "__iter__"):
        raise ValueError(f"labels {labels!r} must be a list of strings, one a scenario")
    labels = list(labels)
    if len(labels) != len(loaded):
        raise ValueError(f"labels has {len(labels)} labels for {len(loaded)} scenarios: give one a scenario")
    for k, label in enumerate(labels):
        if not isinstance(label, str) or not label:
            raise ValueError(f"labels[{k}] {label!r} must be a non-empty string")
        if labels.index(label) != k:
            raise ValueError(f"labels: {label!r} is given twice; each scenario's results need a key of their own")
    return labels


def sweep(scenarios, seeds="1-30", overrides=None, trials=None, jobs=1, frame=False, labels=None):
    """Runs each scenario with each seed, as `dqlcs sweep` does, and returns its seeds.csv: a
    record array of one row a seed (the seed, then every metric column); for a list of scenarios,
    a dict of them by label (`labels`, one a scenario; by default the scenarios' names, which must
    then differ). Threads: `jobs` (the results do not depend on it)."""
    single = not isinstance(scenarios, (list, tuple))
    loaded = [_scenario(s, overrides) for s in ([scenarios] if single else scenarios)]
    keys = _labels(loaded, None if single else labels)
    seed_list = _seeds(seeds)
    results = _dqlcs.sweep(loaded, seed_list, _trials(trials), _jobs(jobs))
    out = {key: _frame(_seed_records(name, columns, rows, seed_list), frame)
           for key, (name, columns, rows) in zip(keys, results)}
    return next(iter(out.values())) if single else out


def compare(scenarios, metric="last20", seeds="1-30", overrides=None, trials=None, jobs=1, resamples=2000,
            labels=None):
    """Compares scenarios over seeds on one metric, as `dqlcs compare` does: a dict with the
    metric, what it means, whether higher is better, each scenario's values over the seeds (by
    label: `labels`, or the scenarios' names, which must then differ), and for every pair the
    Mann-Whitney p and U, Vargha-Delaney A12, the median difference, its bootstrap 95% interval
    and the better one (None when p >= 0.05)."""
    if not isinstance(scenarios, (list, tuple)) or len(scenarios) < 2:
        raise ValueError("compare takes a list of two or more scenarios")
    loaded = [_scenario(s, overrides) for s in scenarios]
    keys = _labels(loaded, labels)
    c = _dqlcs.compare(loaded, _seeds(seeds), str(metric), _trials(trials), _jobs(jobs), int(resamples))
    c["values"] = dict(zip(keys, c["values"]))
    for p in c["pairs"]:
        p["a"], p["b"] = keys[p["a"]], keys[p["b"]]
        p["better"] = None if p["better"] is None else keys[p["better"]]
    return c


def metrics(trials, scenario="approach_goal", overrides=None, last=20, criterion=15.0):
    """A run's metrics, the columns of `dqlcs sweep`'s seeds.csv, of trials a learner of your own
    ran: `trials` a sequence of (cycles, outcome, sim_time_ns, cost), or records with those fields
    (what dqlcs.run returns, or what you gathered from Env infos), in the order they ran, scored as
    the scenario's plan's trials 1..n (its plan cut or stretched to n trials, as --trials does). A
    dict by column name ("main.last20", "run.criterion_cycles", "run.sim_s", ...): NaN where a
    metric does not apply, inf for a criterion never reached."""
    if isinstance(last, bool) or not isinstance(last, (int, np.integer)) or not 1 <= int(last) <= 1_000_000:
        raise ValueError(f"last {last!r} must be an integer from 1 to 1000000")
    rows = []
    for k, t in enumerate(trials):
        try:
            cycles, outcome, ns, cost = ((t["cycles"], t["outcome"], t["sim_time_ns"], t["cost"])
                                         if not isinstance(t, tuple) else t)
        except (KeyError, IndexError, ValueError, TypeError) as e:
            raise ValueError(f"trial {k + 1}: {t!r} is not (cycles, outcome, sim_time_ns, cost)") from e
        rows.append((int(cycles), str(outcome), int(ns), float(cost)))
    return _dqlcs.metrics(_scenario(scenario, overrides), rows, int(last), float(criterion))


def compare_samples(a, b, resamples=2000, seed=0):
    """Two samples over seeds (e.g. your learner's last-20 means and dqlcs.sweep's), compared as
    `dqlcs compare` compares two scenarios: a dict with each one's n, median, q1, q3 and mean, the
    two-sided Mann-Whitney U and p (exact for small samples without ties), Vargha-Delaney A12 of a
    against b (P(a > b) + P(a = b)/2) with its 95% bootstrap interval and magnitude, and the median
    difference with its bootstrap interval. inf ranks above every number ("never reached"); NaN is
    refused. The intervals are drawn from dqlcs's own stream, seeded by `seed`."""
    if isinstance(resamples, bool) or not isinstance(resamples, (int, np.integer)):
        raise ValueError(f"resamples {resamples!r} must be an integer")
    return _dqlcs.compare_samples(np.asarray(a, dtype=float), np.asarray(b, dtype=float), int(resamples),
                                  checked_seed(seed))
