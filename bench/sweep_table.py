"""Issue 42's search table: each trial of one or more ``asp-jax sweep --objective time`` directories (the
replicates of one space at different seed bases), grouped by the options it sets on top of the base config.

    python bench/sweep_table.py docs/data/sweeps/ur3e_parallel_s0 docs/data/sweeps/ur3e_parallel_s0b \\
        docs/data/sweeps/ur3e_parallel_s5 docs/data/sweeps/ur3e_parallel_s10 [--episode E] [--json PATH]

Per option (a trial's ``td3`` values that differ from ``--base``; ``v_min``/``v_max`` only with a C51 critic):
- each replicate's seconds to mean evaluation success 0.8 over its 5 seeds (compile included, the sweep's
  ``time_to_target_s``; "-" where it never got there within the budget) and the episode it happened at;
- the median seconds per 100 episodes of 5 seeds after the first evaluation (throughput alone);
- every seed's evaluation success at episode ``E`` (default: the last episode every trial reached), as the
  mean [BCa 95 % CI] over the seeds of all replicates, and against the reference trial (no options) the
  difference, the permutation p (two-sided; exact up to 100,000 splits, else 10,000 random ones) and its
  Holm-adjusted value over the options, with ``asp_jax.apps.stats``.
"""

from __future__ import annotations

import argparse
import csv
import math
import statistics
import sys
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def options(td3: dict, base: dict) -> str:
    diff = {k: v for k, v in td3.items() if k in base and v != base[k] and k not in ("v_min", "v_max")}
    if td3.get("num_atoms"):  # a C51 critic: its support always
        diff["num_atoms"] = f"{td3['num_atoms']} on [{td3['v_min']:g}, {td3['v_max']:g}]"
    return ", ".join(f"{k}={v}" for k, v in sorted(diff.items())) or "(the fast config)"


def _p(p: float) -> str:
    return "< 0.001" if p < 0.001 else f"{p:.3f}"


def trials(sweep: Path, base: dict) -> list[dict]:
    by_group = {int(r["group"]): r for r in csv.DictReader(open(sweep / "trials.csv"))}
    out = []
    for g, r in sorted(by_group.items()):
        d = sweep / f"group_{g}"
        td3 = yaml.safe_load(open(d / "config.yaml"))["td3"]
        curves: dict[int, dict[int, tuple[float, float]]] = {}
        for m in csv.DictReader(open(d / "metrics.csv")):
            if m.get("eval_success") not in (None, "", "nan"):
                curves.setdefault(int(m["seed"]), {})[int(m["episode"])] = (float(m["eval_success"]),
                                                                          float(m["wall_time"]))
        walls = sorted({w for c in curves.values() for _, w in c.values()})
        t, ep = float(r["time_to_target_s"]), float(r["episodes_to_target"])
        out.append({"sweep": sweep.name, "group": g, "options": options(td3, base), "curves": curves,
                    "time_s": None if math.isnan(t) else t,
                    "episode": None if math.isnan(ep) else int(ep),
                    "last": min(max(c) for c in curves.values()),
                    "per_100": statistics.median(np.diff(walls)) if len(walls) > 1 else float("nan")})
    return out


def main(argv=None) -> None:
    from asp_jax import config as C
    from asp_jax.apps import stats

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweeps", nargs="+", type=Path)
    p.add_argument("--base", default=str(ROOT / "configs" / "ur3e_sparse_her_fast.yaml"))
    p.add_argument("--episode", type=int, help="the episode compared (default: the last every trial reached)")
    p.add_argument("--json", help="write the rows to this file")
    a = p.parse_args(argv)
    base = C.to_dict(C.load(a.base))["td3"]
    rows = [t for s in a.sweeps for t in trials(s, base)]
    E = a.episode or min(t["last"] for t in rows)
    names = list(dict.fromkeys(t["options"] for t in rows))
    ref = "(the fast config)"
    at = {n: np.array([c[E][0] for t in rows if t["options"] == n for c in t["curves"].values() if E in c])
          for n in names}
    cmp = {r["a"]: r for r in stats.compare([(n, at[n], ref, at[ref]) for n in names if n != ref])}
    print(f"| options | s to 0.8 (episode), per replicate | median s | s / 100 episodes | success at {E} "
          "[BCa 95 % CI] (seeds) | vs the fast config: diff, p (Holm) |")
    print("|---|---|---:|---:|---|---|")
    table = []
    for n in names:
        reps = [t for t in rows if t["options"] == n]
        times = [t["time_s"] for t in reps]
        cell = ", ".join(f"{t['time_s']:.0f} ({t['episode']})" if t["time_s"] is not None else "- (never)"
                         for t in reps)
        med = statistics.median([x if x is not None else math.inf for x in times])
        s = stats.summary(at[n])
        c = cmp.get(n)
        vs = "reference" if c is None else f"{c['diff']:+.2f}, p {_p(c['p'])} ({_p(c['p_holm'])})"
        per100 = statistics.median(t["per_100"] for t in reps)
        print(f"| {n} | {cell} | {med:.0f} | {per100:.1f} | {s['mean']:.2f} [{s['ci'][0]:.2f}, {s['ci'][1]:.2f}]"
              f" ({s['n']}) | {vs} |")
        table.append({"options": n, "replicates": [{k: t[k] for k in ("sweep", "group", "time_s", "episode",
                                                                        "per_100")} for t in reps],
                      "median_time_s": med, "episode_compared": E, "success": s, "vs_reference": c})
    if a.json:
        from asp_jax.files import atomic_write_json

        atomic_write_json(a.json, {"episode": E, "rows": table})


if __name__ == "__main__":
    main()
