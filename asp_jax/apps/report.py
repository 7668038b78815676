"""``asp-jax report``: RESULTS.md's tables generated from a registry of experiments and their data (issue 41).

The registry (``docs/results.yaml``) lists every reported experiment: its config, its data directories
under ``docs/data/`` (the pieces of one config's seeds combine, as in ``asp-jax plot``), the episode at
which it is compared, its seeds, its loop and the thesis's reading (a number where the thesis's figure
gives one, with its section). Its tables name experiments as rows and, optionally, pairs to compare.
An entry compares evaluation success unless it names another ``column`` of metrics.csv, and with
``last: N`` each seed's mean over its last N evaluations up to its episode; a table with ``thesis: false``
(rows beyond the thesis) leaves out the thesis, reading and verdict columns.

``asp-jax report`` writes each table between the markers ``<!-- report:NAME -->`` and ``<!-- /report:NAME
-->`` of RESULTS.md, or of the file the table names (``file: README.md``); the text around them is the
author's. Each row gives its column (evaluation success unless it names another) at the
compared episode: mean, BCa bootstrap 95 % CI over seeds, per-seed values, interquartile mean
(``asp_jax.apps.stats``); the verdict against a numeric thesis reading is "within noise" where the CI holds it,
else "above" or "below" it; a table's pairs get exact permutation tests with Holm's correction over the
table. ``asp-jax report --check`` writes nothing and exits non-zero when RESULTS.md's tables differ from
what the data give, when an id of the registry's ``required`` list has no row (and no ``dropped`` reason),
or when a row's data lacks its seeds or its episode.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import yaml

from asp_jax.apps import plots, stats
from asp_jax.errors import UserError
from asp_jax.files import atomic_write_text, read_text

ROOT = Path(".")  # paths in the registry are relative to the checkout, where the command runs
REGISTRY = ROOT / "docs" / "results.yaml"
RESULTS = ROOT / "docs" / "RESULTS.md"
ENTRY_FIELDS = {"figure", "label", "config", "data", "episode", "seeds", "loop", "thesis", "covers", "verdict",
                "note", "column", "last"}
# a table: column (every row's metrics.csv column here), alternative (of its comparisons: two-sided, or
# one-sided greater / less), only_compare (its comparisons without the rows, shown by another table)
TABLE_FIELDS = {"title", "rows", "compare", "thesis", "file", "brief", "column", "alternative", "only_compare"}
COLUMN = "eval_success"  # what a row gives unless its entry names another metrics.csv column


@dataclass(frozen=True)
class Entry:
    id: str
    figure: str
    label: str
    config: str
    data: tuple[str, ...]
    episode: int
    seeds: int
    loop: str = "–"
    thesis: dict = field(default_factory=dict)  # {"reading": text, "value": number or absent, "section": text}
    covers: tuple[str, ...] = ()
    verdict: str = ""  # for a reading without a number
    note: str = ""
    column: str = COLUMN  # the metrics.csv column compared
    last: int = 1  # each seed's mean over its last `last` evaluations up to `episode` (1: the value at `episode`)


@dataclass(frozen=True)
class Registry:
    path: Path
    experiments: dict[str, Entry]
    tables: dict[str, dict]  # name -> {"title", "rows": [ids], "compare": [[a, b], ...]}
    required: tuple[str, ...]
    dropped: dict[str, str]


def _fail(path: Path, msg: str):
    raise UserError(f"{path}: {msg}")


def load(path: Path = REGISTRY) -> Registry:
    """The registry, validated: one line naming the file and the entry for anything malformed."""
    path = Path(path)
    try:
        data = yaml.safe_load(read_text(path, "results registry"))
    except OSError as e:
        raise UserError(str(e)) from None
    except yaml.YAMLError as e:
        _fail(path, f"not valid YAML: {getattr(e, 'problem', e)}")
    if not isinstance(data, dict) or not isinstance(data.get("experiments"), dict):
        _fail(path, "expected a mapping with 'experiments' (id -> entry), 'tables', 'required', 'dropped'")
    exps = {}
    for eid, e in data["experiments"].items():
        if not isinstance(e, dict):
            _fail(path, f"experiment {eid!r}: expected a mapping")
        unknown = sorted(set(e) - ENTRY_FIELDS)
        missing = [k for k in ("figure", "label", "config", "data", "episode", "seeds") if k not in e]
        if unknown or missing:
            _fail(path, f"experiment {eid!r}: " + (f"unknown field {unknown[0]!r}" if unknown
                                                     else f"missing field {missing[0]!r}"))
        thesis = e.get("thesis") or {}
        if "value" in thesis and not isinstance(thesis["value"], (int, float)):
            _fail(path, f"experiment {eid!r}: thesis.value = {thesis['value']!r}: expected a number")
        if "value" not in thesis and not e.get("verdict"):
            _fail(path, f"experiment {eid!r}: without a numeric thesis.value it needs a 'verdict'")
        column, last = str(e.get("column", COLUMN)), e.get("last", 1)
        if column not in plots.table_columns():
            _fail(path, f"experiment {eid!r}: column {column!r} is not a metrics.csv column")
        if not isinstance(last, int) or isinstance(last, bool) or last < 1:
            _fail(path, f"experiment {eid!r}: last = {last!r}: expected a whole number of evaluations, at least 1")
        data_dirs = e["data"] if isinstance(e["data"], list) else [e["data"]]
        exps[str(eid)] = Entry(id=str(eid), figure=str(e["figure"]), label=str(e["label"]), config=str(e["config"]),
                               data=tuple(str(d) for d in data_dirs), episode=int(e["episode"]),
                               seeds=int(e["seeds"]), loop=str(e.get("loop", "–")), thesis=dict(thesis),
                               covers=tuple(str(c) for c in e.get("covers", ())), verdict=str(e.get("verdict", "")),
                               note=str(e.get("note", "")), column=column, last=last)
    tables = data.get("tables") or {}
    for name, t in tables.items():
        t = t or {}
        unknown = sorted(set(t) - TABLE_FIELDS)
        if unknown:
            _fail(path, f"table {name!r}: unknown field {unknown[0]!r}; fields: {', '.join(sorted(TABLE_FIELDS))}")
        if "column" in t and t["column"] not in plots.table_columns():
            _fail(path, f"table {name!r}: column {t['column']!r} is not a metrics.csv column")
        if t.get("alternative", "two-sided") not in stats.ALTERNATIVES:
            _fail(path, f"table {name!r}: alternative {t['alternative']!r}: expected one of "
                        f"{', '.join(stats.ALTERNATIVES)}")
        for rid in t.get("rows", []):
            if rid not in exps:
                _fail(path, f"table {name!r}: row {rid!r} is not an experiment")
        for pair in t.get("compare", []):
            if not (isinstance(pair, list) and len(pair) == 2 and all(p in t["rows"] for p in pair)):
                _fail(path, f"table {name!r}: compare {pair!r}: expected [a, b], both rows of the table")
    return Registry(path, exps, {str(k): dict(v or {}) for k, v in tables.items()},
                    tuple(str(r) for r in data.get("required") or ()),
                    {str(k): str(v) for k, v in (data.get("dropped") or {}).items()})


# -- the numbers -----------------------------------------------------------------------------------------


def values(entry: Entry, root: Path = ROOT) -> np.ndarray:
    """The per-seed value of the entry's column (evaluation success unless it names another) at its episode,
    from its data directories (combined); with ``last`` = N > 1 each seed's mean over the last N evaluations
    up to that episode. NaN for a seed without the episode (or one of the N)."""
    dirs = [root / d for d in entry.data]
    for d in dirs:
        if not (d / "metrics.csv").is_file():
            raise UserError(f"{entry.id}: {d} has no metrics.csv")
    runs = plots.load_runs(dirs)  # one run per config: seed pieces of one config combine
    if len(runs) != 1:
        raise UserError(f"{entry.id}: its data directories are not the seed pieces of one config "
                        f"({', '.join(entry.data)})")
    r = runs[0]
    t = r.table.get(entry.column, np.full((r.n_seeds, len(r.episodes)), np.nan))
    evaluated = np.flatnonzero(np.isfinite(t).any(axis=0) & (r.episodes <= entry.episode))[-entry.last:]
    if len(evaluated) < entry.last or r.episodes[evaluated[-1]] != entry.episode:
        return np.full(r.n_seeds, np.nan)
    return t[:, evaluated].mean(axis=1)  # NaN where a seed lacks one of them


def problems(entry: Entry, vals: np.ndarray) -> list[str]:
    """What the entry's data lack: seeds, or the episode on some seed."""
    out = []
    if len(vals) < entry.seeds:
        out.append(f"{entry.id}: {len(vals)} seeds in {', '.join(entry.data)}, the registry says {entry.seeds}")
    missing = int(np.sum(~np.isfinite(vals)))
    if missing:
        out.append(f"{entry.id}: {missing} of {len(vals)} seeds have no evaluation at episode {entry.episode:,}")
    return out


def verdict(entry: Entry, ci: tuple[float, float]) -> str:
    if "value" not in entry.thesis:
        return entry.verdict
    v, (lo, hi) = float(entry.thesis["value"]), ci
    if not np.isfinite(lo):
        return "–"
    if lo <= v <= hi:
        return "within noise of the thesis's reading"
    return "above the thesis's reading" if lo > v else "below the thesis's reading"


def _cell(vals: np.ndarray, per_seed: bool = True) -> str:
    if not len(stats.finite(vals)):
        return "–"
    s = stats.summary(stats.finite(vals))
    lo, hi = s["ci"]
    seeds = f" ({', '.join(f'{x:.2f}' for x in s['values'])})" if per_seed else ""
    return f"{s['mean']:.2f} [{lo:.2f}, {hi:.2f}]{seeds}"


def _when(e: Entry, metric: bool) -> str:
    """The episode cell: the episode, or the evaluations averaged; with ``metric`` the column's name too."""
    s = f"{e.episode:,}" if e.last == 1 else f"last {e.last} to {e.episode:,}"
    return f"{s}, {e.column.replace('_', ' ')}" if metric else s


def table_entry(reg: Registry, table: str, rid: str) -> Entry:
    """Experiment ``rid`` as table ``table`` shows it: with the table's ``column`` where it names one."""
    column = reg.tables[table].get("column")
    e = reg.experiments[rid]
    return replace(e, column=str(column)) if column else e


def render_table(reg: Registry, name: str, vals: dict[tuple[str, str], np.ndarray]) -> str:
    """One table's Markdown: a row per experiment, then its comparisons. A table with ``thesis: false``
    (rows beyond the thesis) has no thesis, reading or verdict columns; where its rows compare different
    columns of metrics.csv, each episode cell names its row's."""
    t = reg.tables[name]
    lines = []
    if t.get("title"):
        lines += [str(t["title"]), ""]
    brief = bool(t.get("brief"))  # the README's: no per-seed values, IQM, loop or data
    thesis = t.get("thesis", True) is not False
    rows = [table_entry(reg, name, rid) for rid in t.get("rows", [])]
    mixed = any(e.column != COLUMN for e in rows)
    what = "mean [BCa 95 % CI]" if mixed else "eval success, mean [BCa 95 % CI]"
    head = (["thesis", "experiment", "thesis's reading", f"asp_jax: {what}", "episode", "verdict"] if brief else
            (["thesis", "experiment", "thesis's reading"] if thesis else ["experiment"])
            + [f"asp_jax: {what} (per seed)", "IQM", "episode", "loop"] + (["verdict"] if thesis else []) + ["data"])
    if not t.get("only_compare"):
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for e in [] if t.get("only_compare") else rows:
        v = vals[(e.id, e.column)]
        s = stats.summary(stats.finite(v))
        reading = str(e.thesis.get("reading", "–"))
        if e.thesis.get("section"):
            reading += f" ({e.thesis['section']})"
        if brief:
            lines.append("| " + " | ".join([e.figure, e.label, reading, _cell(v, per_seed=False), _when(e, mixed),
                                            verdict(e, s["ci"])]) + " |")
            continue
        data = ", ".join(f"`{Path(d).name}`" for d in e.data)
        cells = (([e.figure, e.label, reading] if thesis else [e.label])
                 + [_cell(v), f"{stats.iqm(v):.2f}", _when(e, mixed), e.loop]
                 + ([verdict(e, s["ci"])] if thesis else []) + [data])
        lines.append("| " + " | ".join(cells) + " |")
    pairs = t.get("compare") or []
    if pairs:
        ea = {e.id: e for e in rows}
        alternative = t.get("alternative", "two-sided")
        res = stats.compare([(ea[a].label, vals[(a, ea[a].column)], ea[b].label, vals[(b, ea[b].column)])
                             for a, b in pairs], alternative=alternative)
        fmt = lambda x, f=".3f": format(x, f) if np.isfinite(x) else "–"
        side = {"two-sided": "", "greater": " one-sided (H1: a above b, fixed in advance)",
                "less": " one-sided (H1: a below b, fixed in advance)"}[alternative]
        lines += [] if t.get("only_compare") else [""]
        lines += [f"Comparisons: exact{side} permutation test of the difference of means over seeds, "
                  f"Holm-corrected over these {len(res)}; P(a > b) over seed pairs", "",
                  "| a | b | a − b | p | p (Holm) | P(a > b) | verdict |", "|---|---|---|---|---|---|---|"]
        for c in res:
            lines.append(f"| {c['a']} | {c['b']} | {c['diff']:+.2f} | {fmt(c['p'])} | {fmt(c['p_holm'])} | "
                         f"{fmt(c['p_improve'], '.2f')} | {c['verdict']} |")
    return "\n".join(lines)


def generate(reg: Registry, root: Path = ROOT) -> tuple[dict[str, str], list[str]]:
    """(table name -> Markdown, problems of the data and of the required rows)."""
    vals, issues = {}, []
    used = {rid for t in reg.tables.values() for rid in t.get("rows", [])}
    for name, t in reg.tables.items():
        for rid in t.get("rows", []):
            e = table_entry(reg, name, rid)
            if (rid, e.column) not in vals:
                vals[(rid, e.column)] = values(e, root)
                issues += problems(e, vals[(rid, e.column)])
    covered = {c for e in reg.experiments.values() if e.id in used for c in (e.id, *e.covers)}
    issues += [f"required row {r!r}: no experiment in a table covers it, and it is not dropped (with a reason)"
               for r in reg.required if r not in covered and r not in reg.dropped]
    return {name: render_table(reg, name, vals) for name in reg.tables}, issues


def _block(name: str) -> re.Pattern:
    return re.compile(rf"(<!-- report:{re.escape(name)} -->\n)(.*?)(<!-- /report:{re.escape(name)} -->)", re.S)


def splice(text: str, tables: dict[str, str], where: Path) -> str:
    """``text`` with each table between its markers; a table without markers is one line."""
    for name, md in tables.items():
        pat = _block(name)
        if not pat.search(text):
            raise UserError(f"{where}: no markers <!-- report:{name} --> ... <!-- /report:{name} --> "
                            f"for table {name!r}")
        text = pat.sub(lambda m, md=md: m.group(1) + md + "\n" + m.group(3), text)
    return text


def run(registry: Path = REGISTRY, results: Path = RESULTS, check: bool = False, root: Path = ROOT) -> list[str]:
    """Writes (or with ``check`` compares) the generated tables: into ``results`` (RESULTS.md), or the file
    a table names (``file:``, relative to ``root``, e.g. README.md); returns the problems found (``check``:
    also each table that differs). Without ``check``, problems of the data stop the write."""
    reg = load(registry)
    tables, issues = generate(reg, root)
    by_file: dict[Path, dict[str, str]] = {}
    for name, md in tables.items():
        target = Path(root) / reg.tables[name]["file"] if reg.tables[name].get("file") else Path(results)
        by_file.setdefault(target, {})[name] = md
    writes = {}
    for target, mine in by_file.items():
        text = read_text(target, "results")
        new = splice(text, mine, target)
        if check:
            issues += [f"{target}: table {name!r} differs from what the data give (run asp-jax report)"
                       for name in mine if _block(name).search(text).group(2) != mine[name] + "\n"]
        elif new != text:
            writes[target] = new
    if check or issues:
        return issues
    for target, new in writes.items():
        atomic_write_text(target, new)
    return []


__all__ = ["Entry", "Registry", "generate", "load", "render_table", "run", "splice", "values", "verdict"]
