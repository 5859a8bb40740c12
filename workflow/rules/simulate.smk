# Beds (one per seed) and runs (one per theta, scene and seed).


rule bed:
    output:
        data="results/beds/bed_seed{seed}.data",
        meta="results/beds/bed_seed{seed}.data.json",
    params:
        sets=set_args(BED_PARAMETERS),
    log:
        "results/logs/bed_seed{seed}.log",
    benchmark:
        "results/benchmarks/bed_seed{seed}.tsv"
    shell:
        "{SALTATION} bed --seed {wildcards.seed} --out {output.data} {params.sets} 2> {log}"


rule run:
    input:
        bed="results/beds/bed_seed{seed}.data",
    output:
        h5="results/runs/{scene}/theta{theta}/seed{seed}.h5",
    params:
        sets=set_args(),
        duration=config["duration"],
        dump="" if config["dump"] else "--no-dump",
    log:
        "results/logs/{scene}_theta{theta}_seed{seed}.log",
    benchmark:
        "results/benchmarks/{scene}_theta{theta}_seed{seed}.tsv"
    shell:
        "{SALTATION} run --bed {input.bed} --theta {wildcards.theta} --scene {wildcards.scene} "
        "--duration {params.duration} --seed {wildcards.seed} --out {output.h5} "
        "{params.dump} {params.sets} > {log} 2>&1"
