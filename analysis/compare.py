"""Compare studies run in their own directories (``snakemake --directory studies/NAME``).

For each study: where transport is sustained from rest, where it survives when
theta is stepped down (continuation), and the flux just above the onset.

    python -m saltation.analysis.compare studies/* --out docs/results_variants.md
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from saltation.analysis.aggregate import by_theta, onset
from saltation.analysis.results import read_summary


def study_row(study_dir):
    """Numbers of one study directory (its results/summary.csv and study.json)."""
    d = Path(study_dir)
    rows = read_summary(d / "results" / "summary.csv")
    with open(d / "results" / "study.json") as fh:
        cfg = json.load(fh)["config"]
    rest = by_theta(rows, "plain", "rest")
    cont = by_theta(rows, "plain", "continued")
    o_rest, o_cont = onset(rest), onset(cont)
    above = [p for p in rest if p["sustained"] > 0.5]
    first = min(above, key=lambda p: p["theta"]) if above else None
    return {
        "study": cfg.get("name", d.name), "changes": cfg.get("parameters", {}),
        "seeds": len(cfg["seeds"]), "thetas": [p["theta"] for p in rest],
        "onset_rest": o_rest, "onset_continued": o_cont,
        "lowest_sustained_theta": first["theta"] if first else math.nan,
        "q_there": first["q"] if first else math.nan,
        "q_there_err": first["q_err"] if first else math.nan,
        "rest": rest, "continued": cont,
    }


def _bracket(o):
    if not math.isfinite(o["theta"]):
        return "not bracketed"
    return f"{o['below']:.4g} - {o['above']:.4g}"


def markdown(rows):
    head = ("| study | change | seeds | onset from rest (died - sustained) | stepped down: "
            "died - survived | lowest theta sustained from rest | q~ there |\n"
            "|---|---|---|---|---|---|---|\n")
    body = ""
    for r in rows:
        ch = ", ".join(f"{k} = {v}" for k, v in r["changes"].items()
                       if k not in ("dump_interval",)) or "defaults"
        q = (f"{r['q_there']:.4f} +- {r['q_there_err']:.4f}" if math.isfinite(r["q_there"])
             else "-")
        body += (f"| {r['study']} | {ch} | {r['seeds']} | {_bracket(r['onset_rest'])} | "
                 f"{_bracket(r['onset_continued'])} | {r['lowest_sustained_theta']:.4g} | {q} |\n")
    return head + body


def figure(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i, r in enumerate(rows):
        for pts, style, lab in ((r["rest"], "o-", "from rest"), (r["continued"], "s--",
                                                                  "stepped down")):
            if not pts:
                continue
            th = np.array([p["theta"] for p in pts])
            q = np.array([p["q"] for p in pts])
            ax.plot(th, q, style, color=f"C{i % 10}", ms=4, lw=0.8,
                    label=f"{r['study']} ({lab})")
    ax.set_xscale("log")
    ax.set_xlabel(r"$\theta$")
    ax.set_ylabel(r"$q_s/(\rho_s\sqrt{(s-1)gD^3})$")
    ax.legend(fontsize=6, ncol=2)
    ax.set_title("Onset in each variant: from rest (solid) and stepped down (dashed)")
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    fig.savefig(Path(out).with_suffix(".pdf"))
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("studies", nargs="+")
    ap.add_argument("--out", required=True, help="markdown table to write")
    ap.add_argument("--figure", help="PNG figure to write (and a PDF beside it)")
    args = ap.parse_args(argv)
    rows = [study_row(s) for s in args.studies
            if (Path(s) / "results" / "study.json").exists()]
    Path(args.out).write_text(markdown(rows))
    if args.figure:
        figure(rows, args.figure)
    print(markdown(rows))


if __name__ == "__main__":
    main()
