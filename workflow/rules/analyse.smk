# Per-run analysis (MDAnalysis on the dump, profiles from the HDF5), the study table,
# the study numbers (onset, fits, Bagnold focus) and figures 1-6 of docs/model.md (figures).


rule profile:
    input:
        h5="results/runs/{scene}/theta{theta}/seed{seed}.h5",
        **({"dump": "results/runs/{scene}/theta{theta}/seed{seed}.dump"} if DUMPS else {}),
    output:
        "results/profiles/{scene}/theta{theta}/seed{seed}.h5",
    log:
        "results/logs/profile_{scene}_theta{theta}_seed{seed}.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/analyse_run.py"


rule profile_strong:
    input:
        h5="results/strong/seed1.h5",
    output:
        "results/profiles/strong/seed1.h5",
    log:
        "results/logs/profile_strong_seed1.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/analyse_run.py"


rule summary:
    input:
        runs=all_runs(),
        continuation=continuation_runs(),
    output:
        report("results/summary.csv", category="Tables",
               caption="../report/summary.rst") if config["report"] else "results/summary.csv",
    log:
        "results/logs/summary.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/summary.py"


rule lifetimes:
    input:
        runs=lifetime_runs(),
    output:
        "results/lifetimes.csv",
    log:
        "results/logs/lifetimes.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/lifetimes.py"


rule aggregate:
    input:
        summary="results/summary.csv",
        profiles=profile_files(),
    output:
        "results/study.json",
    log:
        "results/logs/aggregate.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/aggregate.py"


rule figures:
    input:
        summary="results/summary.csv",
        study="results/study.json",
        runs=all_runs(),
        profiles=profile_files(),
        # figure 4: one seed's profiles of the plain scene; figure 5: the plain scene's
        profiles_first_seed=profile_files(["plain"], SEEDS[:1]),
        profiles_plain=profile_files(["plain"]),
        strong=strong_files(),
    output:
        **{n: (report(p, category="Figures", caption=f"../report/{n}.rst")
               if config["report"] else p) for n, p in figure_outputs().items()},
    params:
        parameters=config["parameters"],
    log:
        "results/logs/figures.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/figures.py"


# Per-run records (analysis/survival/records.py): one small JSON per run from rest and per lifetime
# run, the rows of docs/onset_statistics.csv with the parameters and versions they were
# made with. They are meant to be committed: a study run again, here or on another machine,
# makes only the runs without a record. The target `records` asks only for the records
# that are missing, so the runs that have one are not in the workflow at all (were they,
# a bed made again for a new run would redo every run of that bed). A record is never
# redone: delete it (or records/) to redo its run.
rule record_rest:
    # a record as soon as its run is done: a study stopped mid-way keeps every finished
    # run as a record to commit, not as a result file it may lose
    priority: 10
    input:
        "results/runs/{scene}/theta{theta}/seed{seed}.h5",
    output:
        RECORD_PATH.format(start="rest", scene="{scene}", theta="{theta}", seed="{seed}"),
    log:
        "results/logs/record_rest_{scene}_theta{theta}_seed{seed}.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/record.py"


rule record_flux:
    # a run from rest as a sample of the saturated flux (the flux-law studies): it may stop
    # once the flux is known to flux_precision
    priority: 10
    input:
        "results/runs/{scene}/theta{theta}/seed{seed}.h5",
    output:
        RECORD_PATH.format(start="flux", scene="{scene}", theta="{theta}", seed="{seed}"),
    log:
        "results/logs/record_flux_{scene}_theta{theta}_seed{seed}.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/record.py"


rule record_saltating:
    # a record as soon as its run is done: a study stopped mid-way keeps every finished
    # run as a record to commit, not as a result file it may lose
    priority: 10
    input:
        "results/lifetime/{scene}/theta{theta}/seed{seed}.h5",
        # the run whose final state it continues: it must have been saltating at its end
        start=lambda wc: lifetime_start(wc).removesuffix(".final.data") + ".h5",
    output:
        RECORD_PATH.format(start="saltating", scene="{scene}", theta="{theta}", seed="{seed}"),
    log:
        "results/logs/record_saltating_{scene}_theta{theta}_seed{seed}.log",
    conda:
        "../envs/saltation.yaml"
    script:
        "../scripts/record.py"


rule records:
    input:
        [p for p in record_files(config) if not os.path.exists(p)],
