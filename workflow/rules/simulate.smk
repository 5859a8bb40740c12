# Beds (one per seed), runs (one per theta, scene and seed), continuation runs that
# step theta down from a saltating state, and one run at a strong wind (figure 6) on its
# own, deeper bed (strong_wind: n_grains).
# Runs write checkpoints (saltation/checkpoint.py) and are started with --resume: a job
# that was killed goes on from its last checkpoint when the workflow is run again.


rule bed:
    output:
        data="results/beds/bed_seed{seed}.data",
        meta="results/beds/bed_seed{seed}.data.json",
    params:
        cli=SALTATION,
        sets=set_args(BED_PARAMETERS),
        fingerprint=fingerprint(BED_PARAMETERS),
    log:
        "results/logs/bed_seed{seed}.log",
    benchmark:
        "results/benchmarks/bed_seed{seed}.tsv"
    conda:
        "../envs/saltation.yaml"
    shell:
        "{params.cli} bed --seed {wildcards.seed} --out {output.data} {params.sets} 2> {log}"


rule run:
    input:
        bed="results/beds/bed_seed{seed}.data",
    output:
        h5="results/runs/{scene}/theta{theta}/seed{seed}.h5",
        state="results/runs/{scene}/theta{theta}/seed{seed}.final.data",
        wind="results/runs/{scene}/theta{theta}/seed{seed}.final.data.wind.json",
        restart="results/runs/{scene}/theta{theta}/seed{seed}.final.data.restart",
        **({"dump": "results/runs/{scene}/theta{theta}/seed{seed}.dump"} if DUMPS else {}),
    params:
        cli=SALTATION,
        sets=set_args(),
        fingerprint=fingerprint(),
        checkpoints=CHECKPOINTS,
        duration=config["duration"],
        dump="" if DUMPS else "--no-dump",
    threads: RANKS
    resources:
        tasks=RANKS,
        cpus_per_task=1,
    log:
        "results/logs/{scene}_theta{theta}_seed{seed}.log",
    benchmark:
        "results/benchmarks/{scene}_theta{theta}_seed{seed}.tsv"
    conda:
        "../envs/saltation.yaml"
    shell:
        "{params.cli} run --bed {input.bed} --theta {wildcards.theta} --scene {wildcards.scene} "
        "--duration {params.duration} --seed {wildcards.seed} --out {output.h5} "
        "--final-state {output.state} {params.dump} --resume {params.checkpoints} "
        "{params.sets} > {log} 2>&1"


rule continuation:
    input:
        state=continuation_start,
        wind=lambda wc: continuation_start(wc) + ".wind.json",
        # read instead of the data file: it keeps the friction variant's contact history
        restart=lambda wc: continuation_start(wc) + ".restart",
    output:
        h5="results/continuation/{scene}/theta{theta}/seed{seed}.h5",
        state="results/continuation/{scene}/theta{theta}/seed{seed}.final.data",
        wind="results/continuation/{scene}/theta{theta}/seed{seed}.final.data.wind.json",
        restart="results/continuation/{scene}/theta{theta}/seed{seed}.final.data.restart",
    params:
        cli=SALTATION,
        sets=set_args(),
        fingerprint=fingerprint(),
        checkpoints=CHECKPOINTS,
        duration=CONT["duration"] if CONT else 0,
    threads: RANKS
    resources:
        tasks=RANKS,
        cpus_per_task=1,
    log:
        "results/logs/continuation_{scene}_theta{theta}_seed{seed}.log",
    benchmark:
        "results/benchmarks/continuation_{scene}_theta{theta}_seed{seed}.tsv"
    conda:
        "../envs/saltation.yaml"
    shell:
        "{params.cli} run --bed {input.state} --continue --theta {wildcards.theta} "
        "--scene {wildcards.scene} --duration {params.duration} --seed {wildcards.seed} "
        "--out {output.h5} --final-state {output.state} --no-dump --resume "
        "{params.checkpoints} {params.sets} > {log} 2>&1"


rule lifetime:
    input:
        state=lifetime_start,
        wind=lambda wc: lifetime_start(wc) + ".wind.json",
        restart=lambda wc: lifetime_start(wc) + ".restart",
    output:
        h5="results/lifetime/{scene}/theta{theta}/seed{seed}.h5",
    params:
        cli=SALTATION,
        sets=set_args(),
        fingerprint=fingerprint(),
        checkpoints=CHECKPOINTS,
        duration=LIFE["duration"] if LIFE else 0,
    threads: RANKS
    resources:
        tasks=RANKS,
        cpus_per_task=1,
    log:
        "results/logs/lifetime_{scene}_theta{theta}_seed{seed}.log",
    benchmark:
        "results/benchmarks/lifetime_{scene}_theta{theta}_seed{seed}.tsv"
    conda:
        "../envs/saltation.yaml"
    shell:
        "{params.cli} run --bed {input.state} --continue --theta {wildcards.theta} "
        "--scene {wildcards.scene} --duration {params.duration} --seed {wildcards.seed} "
        "--out {output.h5} --no-dump --resume {params.checkpoints} {params.sets} > {log} 2>&1"


rule strong_bed:
    output:
        data="results/beds/strong_seed1.data",
        meta="results/beds/strong_seed1.data.json",
    params:
        cli=SALTATION,
        sets=set_args(BED_PARAMETERS, **STRONG_GRAINS),
        fingerprint=fingerprint(BED_PARAMETERS),
    log:
        "results/logs/strong_bed_seed1.log",
    benchmark:
        "results/benchmarks/strong_bed_seed1.tsv"
    conda:
        "../envs/saltation.yaml"
    shell:
        "{params.cli} bed --seed 1 --out {output.data} {params.sets} 2> {log}"


rule strong_wind:
    input:
        bed="results/beds/strong_seed1.data",
    output:
        h5="results/strong/seed1.h5",
    params:
        cli=SALTATION,
        sets=set_args(**STRONG_GRAINS, stop_when_settled="false", flux_precision=0),
        fingerprint=fingerprint(),
        checkpoints=CHECKPOINTS,
        u_star=STRONG["u_star"] if STRONG else 0,
        duration=STRONG["duration"] if STRONG else 0,
    threads: RANKS
    resources:
        tasks=RANKS,
        cpus_per_task=1,
    log:
        "results/logs/strong_seed1.log",
    benchmark:
        "results/benchmarks/strong_seed1.tsv"
    conda:
        "../envs/saltation.yaml"
    shell:
        "{params.cli} run --bed {input.bed} --u-star {params.u_star} --scene plain "
        "--duration {params.duration} --seed 1 --out {output.h5} --no-dump --resume "
        "{params.checkpoints} {params.sets} > {log} 2>&1"
