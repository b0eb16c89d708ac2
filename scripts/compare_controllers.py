"""Regenerate docs/controllers-comparison.md and docs/figures/controllers/ (issue 11).

    python scripts/compare_controllers.py [--jobs 2] [--models reference,rig] [--only SECTIONS]
        [--resume]

For each model (the reference model and the 3D rig): the whole scenario library (every
shipped scenario but the paper's and drive-torsion, a line-fed torsion demonstration with no
traction control to compare) x the shipped controllers, per axle; drop-axle2 also per bogie
and per vehicle (least-slip); the paper's three controlled cases over their first 30 s x the
shipped controllers; and, on the reference model, the paper's cases over their full 200 s
under ``fuzzy`` and ``paper-fuzzy`` (per axle and per vehicle, least-slip). Each scenario's
own creep law. All runs go through one pool of processes (slipmj.compare.run_many); the
tables and figures are copied into docs/. The closing paragraphs of
docs/controllers-comparison.md are docs/controllers-comparison-notes.md (hand-written: what
the tables show).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from slipmj.compare import SHIPPED, is_braking, run_many, write_figures, write_table  # noqa: E402
from slipmj.scenarios import list_scenarios  # noqa: E402

PAPER = ("paper-case1", "paper-case2", "paper-case3")
NOT_COMPARED = ("paper-no-control", "drive-torsion")
PAPER_T_END = 30.0
"""[s] the paper's cases under every controller: their first 30 s (start transient and
settling); the full 200 s under fuzzy and paper-fuzzy only (docs/paper-results-*.md has
paper-fuzzy under every mechanism at 200 s)."""
GROUPED = ("drop-axle2",)
AXLE = ("axle", "least-slip")
GROUPS = (("bogie", "least-slip"), ("vehicle", "least-slip"))
FULL = ("fuzzy", "paper-fuzzy")


def library() -> list[str]:
    return [s for s in list_scenarios() if s not in NOT_COMPARED and s not in PAPER]


def plan(models: list[str]) -> list[tuple[str, tuple]]:
    """(section, job) for every run; jobs are slipmj.compare.run_one's tuples."""
    out = []
    for model in models:
        for sc in library():
            for c in SHIPPED:
                if c == "paper-fuzzy" and is_braking(sc):
                    continue  # traction-only: a braking run refuses it
                out.append((f"{model}/axle", (sc, c, *AXLE, model, None, None)))
        for sc in PAPER:
            for c in SHIPPED:
                out.append((f"{model}/paper", (sc, c, *AXLE, model, None, PAPER_T_END)))
        for sc in GROUPED:
            for c in SHIPPED:
                for m in GROUPS:
                    out.append((f"{model}/groups", (sc, c, *m, model, None, None)))
        if model != "reference":
            continue  # the rig's 200 s fuzzy runs would be the longest of the lot (~2 min each)
        for sc in PAPER:
            for c in FULL:
                for m in (AXLE, GROUPS[1]):
                    out.append((f"{model}/paper-full", (sc, c, *m, model, None, None)))
    return out


TITLES = {
    "axle": "Per axle, the scenario library",
    "paper": f"Per axle, the paper's cases (first {PAPER_T_END:g} s)",
    "groups": "Per bogie and per vehicle (least-slip), drop-axle2",
    "paper-full": "The paper's cases over 200 s: fuzzy and paper-fuzzy",
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--models", default="reference,rig")
    ap.add_argument("--work", default=str(ROOT / "runs" / "compare-docs"))
    ap.add_argument(
        "--only",
        default="",
        help="comma-separated sections (MODEL or MODEL/axle|paper|groups|paper-full); default: all",
    )
    ap.add_argument(
        "--resume", action="store_true", help="reuse the runs kept in --work (same code only)"
    )
    args = ap.parse_args()
    models = [m.strip() for m in args.models.split(",") if m.strip()]
    work = Path(args.work)
    t0 = time.perf_counter()
    todo = plan(models)
    if args.only:
        only = {x.strip() for x in args.only.split(",") if x.strip()}
        todo = [(sec, job) for sec, job in todo if sec in only or sec.split("/")[0] in only]
    # model by model in the order given; in each the longest runs first (every controller
    # but the compiled paper-fuzzy, the full-length runs), so that the pool's tail is short
    order = sorted(
        range(len(todo)),
        key=lambda k: (
            models.index(todo[k][1][4]),
            todo[k][1][1] == "paper-fuzzy",
            -(todo[k][1][6] or 1e9),
        ),
    )
    # finished runs are kept in the work folder; --resume reuses them (same code only: the
    # cache knows the job, not the code), otherwise they are run afresh
    cache = work / "runs"
    if not args.resume and cache.is_dir():
        shutil.rmtree(cache)
    results = run_many([todo[k][1] for k in order], jobs=args.jobs, cache=cache)
    by_section: dict[str, list] = {}
    for k, res in zip(order, results, strict=True):
        by_section.setdefault(todo[k][0], []).append(res)
    wall = time.perf_counter() - t0
    docs = ROOT / "docs"
    figs_dir = docs / "figures" / "controllers"
    figs_dir.mkdir(parents=True, exist_ok=True)
    text = [
        "# Controllers compared (reference model and 3D rig)",
        "",
        f"Produced by `python scripts/compare_controllers.py {' '.join(sys.argv[1:])}`".rstrip()
        + f" ({len(todo)} runs; {wall:.0f} s wall in {args.jobs} processes"
        + (", runs kept from an earlier call not counted" if args.resume else "")
        + "). Metrics from each run's own series (slipmj/run/metrics.py "
        "`adhesion_metrics`): 'use' is the creep force over the law's peak at that moment's "
        "friction, load and speed; event columns are the worst over the scenario's friction "
        "events (use: the worst changed axle's mean over the window; '+2 s': all axles from "
        "2 s after the change); sliding and slide starts per changed axle per event; 'cut': "
        "time from a change until every changed axle's torque is within r x the new peak "
        "force. Each scenario's own creep law (ramp-wet: Polach; the others: SHE).",
        "",
    ]
    for model in models:
        text += [f"## {model} model", ""]
        for key, title in TITLES.items():
            res = by_section.get(f"{model}/{key}", [])
            if not res:
                continue
            sub = work / model / key
            sub.mkdir(parents=True, exist_ok=True)
            write_table([row for row, _ in res], sub)
            if key in ("axle", "paper"):
                figs: dict[str, list] = {}
                for row, fig in res:
                    if fig is not None:
                        figs.setdefault(row["scenario"], []).append((row["controller"], fig))
                for items in figs.values():
                    items.sort(key=lambda x: x[0])
                for png in write_figures(figs, sub, model):
                    name = png.name if model == "reference" else f"{png.stem}-{model}.png"
                    shutil.copy(png, figs_dir / name)
            text += [f"### {title}", "", (sub / "comparison.md").read_text()]
    notes = docs / "controllers-comparison-notes.md"
    if notes.is_file():
        text += [notes.read_text()]
    text += [
        "Figures: `docs/figures/controllers/<scenario>.png` (reference model) and "
        "`<scenario>-rig.png` (rig): rail speed, slip velocity and torque of the first "
        "disturbed axle, per-axle mechanism, every controller overlaid.",
    ]
    (docs / "controllers-comparison.md").write_text("\n".join(text) + "\n")
    print(f"wrote docs/controllers-comparison.md ({wall:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
