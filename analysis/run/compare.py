"""Compare studies run in their own directories (``snakemake --directory studies/NAME``).

For each study: where transport is sustained from rest, where it survives when
theta is stepped down (continuation), and the flux just above the onset.

    python -m saltation.analysis.run.compare studies/* --out docs/variants.md

With ``--scaling REFERENCE SCALED`` it instead compares the dimensionless saturated
flux of two studies at the same theta (claim 7: same Shields and Reynolds numbers,
different physical parameters):

    python -m saltation.analysis.run.compare --scaling studies/claim7_reference \
        studies/claim7_scaled --out docs/claim7.md --figure docs/figures/claim7.png
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from saltation.analysis.run.aggregate import by_theta, jump_test, onset
from saltation.analysis.run.results import read_summary
from saltation.atomic import write_pages
from saltation.parameters import ConfigError, check_writable, exits_on_bad_input
from saltation.readers import read_study_numbers


def _summary_path(study_dir):
    return Path(study_dir) / "results" / "summary.csv"


def _config(study_dir):
    """The config a study ran with (from its results/study.json)."""
    return read_study_numbers(Path(study_dir) / "results" / "study.json")["config"]


def _describe(changes, sep=" = "):
    """The parameter changes of a study as text ("defaults" when there are none)."""
    return ", ".join(f"{k}{sep}{v}" for k, v in changes.items()
                     if k != "dump_interval") or "defaults"


def study_row(study_dir):
    """Numbers of one study directory (its results/summary.csv and study.json)."""
    d = Path(study_dir)
    rows = read_summary(_summary_path(d))
    cfg = _config(d)
    rest = by_theta(rows, "plain", "rest")
    cont = by_theta(rows, "plain", "continued")
    o_rest, o_cont = onset(rest), onset(cont)
    above = [p for p in rest if p["sustained"] > 0.5]
    first = min(above, key=lambda p: p["theta"]) if above else None
    return {
        "study": cfg.get("name", d.name), "changes": cfg.get("parameters", {}),
        "seeds": len(cfg["seeds"]), "onset_rest": o_rest, "onset_continued": o_cont,
        "lowest_sustained_theta": first["theta"] if first else math.nan,
        "jump": jump_test(rest), "rest": rest, "continued": cont,
    }


def scaling_rows(reference_dir, scaled_dir):
    """Per theta run in both studies (from rest, plain scene) with transport in both:
    both fluxes, their ratio and the difference in units of its combined error."""
    ref, sca = ({p["theta"]: p for p in by_theta(read_summary(_summary_path(d)), "plain",
                                                  "rest")} for d in (reference_dir, scaled_dir))
    rows = []
    for theta in sorted(set(ref) & set(sca)):
        a, b = ref[theta], sca[theta]
        if a["q"] <= 0 or b["q"] <= 0:
            continue  # transport died in one of them: no ratio of saturated fluxes
        err = math.hypot(a["q_err"], b["q_err"])
        rows.append({"theta": theta, "n_ref": a["n"], "n_scaled": b["n"],
                     "q_ref": a["q"], "q_ref_err": a["q_err"], "q_scaled": b["q"],
                     "q_scaled_err": b["q_err"], "ratio": b["q"] / a["q"],
                     "ratio_err": abs(b["q"] / a["q"]) * math.hypot(a["q_err"] / a["q"],
                                                                    b["q_err"] / b["q"]),
                     "sigma": (b["q"] - a["q"]) / err if err > 0 else math.nan})
    return rows


def scaling_markdown(rows, ref_changes, scaled_changes):
    head = ("# Claim 7: the same dimensionless flux in other units\n\n"
            "Made by `make claim7` (the studies of `config/claim7/`, then "
            "`python -m saltation.analysis.run.compare --scaling ...`); figure: "
            "[figures/claim7.png](figures/claim7.png).\n\n"
            f"Reference: {_describe(ref_changes)}. Scaled: {_describe(scaled_changes)}.\n\n"
            "| theta | seeds (ref / scaled) | q~ reference | q~ scaled | ratio | difference "
            "/ error |\n|---|---|---|---|---|---|\n")
    body = "".join(
        f"| {r['theta']:.4g} | {r['n_ref']} / {r['n_scaled']} | {r['q_ref']:.4f} +- "
        f"{r['q_ref_err']:.4f} | {r['q_scaled']:.4f} +- {r['q_scaled_err']:.4f} | "
        f"{r['ratio']:.3f} +- {r['ratio_err']:.3f} | {r['sigma']:+.1f} |\n" for r in rows)
    weighted = [(1.0 / r["ratio_err"] ** 2, r["ratio"]) for r in rows if r["ratio_err"] > 0]
    if weighted:
        total = sum(w for w, _ in weighted)
        mean = sum(w * x for w, x in weighted) / total
        body += (f"\nWeighted mean ratio over the theta: {mean:.3f} +- "
                 f"{1.0 / math.sqrt(total):.3f}.\n")
    return head + body


def scaling_figure(rows, out):
    """(a) both fluxes against theta, (b) their ratio with its error."""
    from saltation.analysis.run.figures import _save  # also selects the Agg backend

    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.8))
    th = [r["theta"] for r in rows]
    ax.errorbar(th, [r["q_ref"] for r in rows], [r["q_ref_err"] for r in rows], fmt="o-",
                ms=5, capsize=3, label="reference (D = 0.2 mm)")
    ax.errorbar([t * 1.03 for t in th], [r["q_scaled"] for r in rows],
                [r["q_scaled_err"] for r in rows], fmt="s--", ms=5, capsize=3,
                label="scaled (D = 0.4 mm)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\theta$")
    ax.set_ylabel(r"$q_s/(\rho_s\sqrt{(s-1)gD^3})$")
    ax.set_title("(a) same Shields and Galileo numbers", fontsize=10)
    ax.legend(fontsize=8)
    bx.errorbar(th, [r["ratio"] for r in rows], [r["ratio_err"] for r in rows], fmt="o",
                ms=5, capsize=3, color="C2")
    bx.axhline(1.0, color="0.4", lw=0.8)
    bx.set_xscale("log")
    for a in (ax, bx):
        a.set_xticks(th, [f"{t:g}" for t in th])
        a.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    bx.set_xlabel(r"$\theta$")
    bx.set_ylabel("scaled / reference")
    bx.set_title("(b) ratio of the dimensionless fluxes", fontsize=10)
    fig.tight_layout()
    _save(fig, out)


def seed_outcomes(label, dirs, thetas=None):
    """Per theta, the outcome of every seed from rest (plain scene) over several study
    directories of the same variant: {theta: {seed: q or None if transport died}}."""
    out = {}
    for d in dirs:
        for r in read_summary(_summary_path(d)):
            if r["scene"] != "plain" or r["start"] != "rest":
                continue
            if thetas is not None and not any(math.isclose(r["theta"], t) for t in thetas):
                continue
            out.setdefault(r["theta"], {})[int(r["seed"])] = r["q_sat"] if r["sustained"] \
                else None
    return label, out


def seeds_markdown(tables):
    seeds = sorted({s for _, t in tables for row in t.values() for s in row})
    head = ("| variant | theta | " + " | ".join(f"seed {s}" for s in seeds)
            + " | sustained |\n|---|---|" + "---|" * (len(seeds) + 1) + "\n")
    body = ""
    for label, t in tables:
        for theta in sorted(t):
            row = t[theta]
            cells = [("-" if s not in row else "died" if row[s] is None else f"{row[s]:.4f}")
                     for s in seeds]
            alive = sum(v is not None for v in row.values())
            body += f"| {label} | {theta:.4g} | " + " | ".join(cells) + f" | {alive}/{len(row)} |\n"
    return head + body


def _bracket(o, points):
    if math.isfinite(o["theta"]):
        return f"{o['below']:.4g} - {o['above']:.4g}"
    if not points:
        return "not run"
    th = [p["theta"] for p in points]
    if any(p["sustained"] > 0.5 for p in points):
        return f"sustained at every theta ({min(th):.4g} - {max(th):.4g})"
    return f"died at every theta ({min(th):.4g} - {max(th):.4g})"


def _jump(j):
    if not math.isfinite(j["q_1"]):
        return "-"
    need = (f"; decided at a bracket under {j['spacing_needed']:.2g}"
            if j["verdict"] == "undecided" and j["spacing_needed"] > 0 else "")
    return (f"{j['verdict']}: {j['q_1']:.4f} +- {j['q_1_err']:.4f} against <= "
            f"{j['q_allowed']:.4f} if continuous (bracket {j['spacing']:.2g}{need})")


def markdown(rows):
    head = ("| study | change | seeds | onset from rest (died - sustained) | stepped down: "
            "died - survived | flux at the lowest sustained theta: jump or undecided |\n"
            "|---|---|---|---|---|---|\n")
    body = ""
    for r in rows:
        body += (f"| {r['study']} | {_describe(r['changes'])} | {r['seeds']} | {_bracket(r['onset_rest'], r['rest'])} | "
                 f"{_bracket(r['onset_continued'], r['continued'])} | {_jump(r['jump'])} |\n")
    return head + body + (
        "\nJump test (`aggregate.jump_test`): a continuous onset inside the bracket that "
        "grows no faster than linearly, with the steepest chord from the lowest sustained "
        "theta to a higher one, allows at most the flux after \"against\" there; "
        "\"jump\" when the measured flux exceeds it by two errors.\n")


def figure(rows, out, theta_max=0.021):
    """One panel per study: flux against theta near the onset, from rest and stepped
    down, the from-rest onset bracket shaded, the jump test's verdict in the title."""
    from saltation.analysis.run.figures import _save  # also selects the Agg backend

    import matplotlib.pyplot as plt
    import matplotlib.ticker

    ncol = min(len(rows), 4)
    nrow = -(-len(rows) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.0 * ncol, 2.5 * nrow), squeeze=False)
    for ax, r in zip(axes.flat, rows):
        # near the onset: up to theta_max, or further where a variant's onset lies higher
        top = max(theta_max, 1.5 * r["lowest_sustained_theta"]) \
            if math.isfinite(r["lowest_sustained_theta"]) else max(p["theta"] for p in r["rest"])
        for pts, style, lab in ((r["rest"], "o-", "from rest"),
                                (r["continued"], "s--", "stepped down")):
            pts = [p for p in pts if p["theta"] <= top * 1.001]
            if pts:
                ax.errorbar([p["theta"] for p in pts], [p["q"] for p in pts],
                            [p["q_err"] for p in pts], fmt=style, ms=3.5, lw=0.9, capsize=2,
                            label=lab)
        o = r["onset_rest"]
        if math.isfinite(o["theta"]):
            ax.axvspan(o["below"], o["above"], color="0.85", zorder=0)
        ax.set_title(f"{r['study']}: {r['jump']['verdict']}\n({_describe(r['changes'], '=')})",
                     fontsize=7.5)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(rows):]:
        ax.set_visible(False)
    for ax in axes.flat:
        ax.set_xlabel(r"$\theta$", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
    for ax in axes[:, 0]:
        ax.set_ylabel(r"$q_s/(\rho_s\sqrt{(s-1)gD^3})$", fontsize=8)
    axes.flat[0].legend(fontsize=6.5, loc="upper left")
    fig.suptitle("Onset in each variant (grey: from-rest bracket; one seed per point)",
                 fontsize=10)
    fig.tight_layout()
    _save(fig, out)


@exits_on_bad_input
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("studies", nargs="*")
    ap.add_argument("--scaling", nargs=2, metavar=("REFERENCE", "SCALED"),
                    help="compare the flux of two studies theta by theta (claim 7)")
    ap.add_argument("--seeds", nargs="+", metavar="LABEL=DIR,DIR",
                    help="per-seed outcomes from rest of each variant over its study "
                         "directories, at the theta of the last directory")
    ap.add_argument("--out", required=True, help="markdown table to write")
    ap.add_argument("--figure", help="PNG figure to write (and a PDF beside it)")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write the table even where it would have fewer rows than now")
    args = ap.parse_args(argv)
    check_writable(args.out, "table")
    if args.figure:
        check_writable(args.figure, "figure")
    if args.scaling:
        ref, sca = args.scaling
        for d in (ref, sca):
            if not _summary_path(d).exists():
                ap.error(f"{d} has no results/summary.csv: run its study first (make claim7)")
        rows = scaling_rows(ref, sca)
        if not rows:
            ap.error(f"{ref} and {sca} have no theta in common")
        text = scaling_markdown(rows, _config(ref).get("parameters", {}),
                                _config(sca).get("parameters", {}))
        write_pages({args.out: text}, args.allow_shrink)
        if args.figure:
            scaling_figure(rows, args.figure)
        print(text)
        return
    if args.seeds:
        tables = []
        for spec in args.seeds:
            label, _, dirs = spec.partition("=")
            dirs = dirs.split(",")
            missing = [d for d in dirs if not _summary_path(d).exists()]
            if not label or missing:
                ap.error(f"--seeds {spec}: give LABEL=DIR,DIR with finished studies "
                         f"(missing: {', '.join(missing) or 'a label'})")
            last = read_summary(_summary_path(dirs[-1]))
            tables.append(seed_outcomes(label, dirs, {r["theta"] for r in last}))
        text = seeds_markdown(tables)
        write_pages({args.out: text}, args.allow_shrink)
        print(text)
        return
    if not args.studies:
        ap.error("name the study directories to compare (or use --scaling or --seeds)")
    rows = [study_row(s) for s in args.studies
            if (Path(s) / "results" / "study.json").exists()]
    if not rows:
        raise ConfigError(f"none of the {len(args.studies)} study folders given has a "
                          "results/study.json: nothing written; run the studies first (make "
                          "variants) or check the paths")
    write_pages({args.out: markdown(rows)}, args.allow_shrink)
    if args.figure:
        figure(rows, args.figure)
    print(markdown(rows))


if __name__ == "__main__":
    raise SystemExit(main())
