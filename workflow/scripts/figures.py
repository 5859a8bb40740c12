"""Figures 1-6 of docs/model.md ("The figures a study produces"; PNG and PDF side by side)."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)

import numpy as np

from saltation import parameters
from saltation.analysis.run import figures
from saltation.readers import read_result, read_study_numbers

smk = snakemake  # noqa: F821
out = smk.output
p = parameters.resolve(smk.params.parameters)
D = p["diameter"]
study = read_study_numbers(smk.input.study)
tc = study.get("theta_c", float("nan"))
runs = list(smk.input.runs)
meta = [(path, read_result(path).attrs) for path in runs]
if "fig1_snapshot" in out.keys():
    # the strongest sustained run (any scene, any seed), its last frame
    path, a = max(((pa, a) for pa, a in meta if not a["settled"]), default=meta[-1],
                  key=lambda x: float(x[1]["theta"]))
    figures.snapshot(a["dump"], float(a["dt"]), out.fig1_snapshot, D,
                     title=f"{a['scene']}, theta = {float(a['theta']):.3g}, last frame")
# figure 2: the four runs nearest the onset, those of the perturb scene first
order = sorted(meta, key=lambda x: (x[1]["scene"] != "perturb",
                                    abs(float(x[1]["theta"]) - (tc if np.isfinite(tc) else 0))))
figures.flux_vs_time([pa for pa, _ in order[:4]], out.fig2_flux_vs_time)
figures.onset(study["branches"], study, out.fig3_onset)
profiles = list(smk.input.profiles)
if "fig4_momentum_transfer" in out.keys():
    # one seed's profiles (the first) of the plain scene, as the rule selects them; figure 5
    # draws the seed means its focus is made of (any scene where the study has no plain one)
    seed0 = list(smk.input.profiles_first_seed)
    figures.momentum_transfer(seed0 or profiles, out.fig4_momentum_transfer, D)
    plain = list(smk.input.profiles_plain) or profiles
    above = [pa for pa in plain
             if not np.isfinite(tc) or read_result(pa, what="profiles file").attrs["theta"] > tc]
    figures.wind_focus(above or plain, study.get("focus", {}), out.fig5_wind_focus, D)
if "fig6_feedback" in out.keys():
    figures.feedback(smk.input.strong[0], out.fig6_feedback, p)
# figure 7 (beyond the six of docs/model.md): the flux in physical units beside measured-flux laws
from saltation.analysis.reports.field import comparison_figure
from saltation.analysis.run.results import read_summary

comparison_figure([r for r in read_summary(smk.input.summary) if r["start"] == "rest"], p,
                  out.fig7_field_comparison)
