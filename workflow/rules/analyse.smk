# Per-run measurements, the study table and the figures.


rule summary:
    input:
        all_runs(),
    output:
        "results/summary.csv",
    log:
        "results/logs/summary.log",
    script:
        "../scripts/summary.py"


rule figures:
    input:
        summary="results/summary.csv",
        runs=all_runs(),
    output:
        flux_theta="results/figures/flux_vs_theta.png",
        flux_time="results/figures/flux_vs_time.png",
    log:
        "results/logs/figures.log",
    script:
        "../scripts/figures.py"
