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
