# Configuration checked before any job starts, and the lists of runs.
import os
import sys
from pathlib import Path

from saltation.parameters import BED_PARAMETERS, check_writable
from saltation.parameters import resolve as resolve_parameters
from saltation.study_config import fingerprint as run_fingerprint
from saltation.study_config import RECORD_PATH, record_files, theta_label, validate

validate(config)
# the study folder (--directory) must take the results: one error now, not a job's traceback
check_writable("results/summary.csv", "study's summary")

# The command line of this Python environment. The interpreter's folder goes first on the
# jobs' PATH, so that the command itself names no path: a study made by one checkout is
# not rerun by another (Snakemake reruns a job whose params change). With
# --software-deployment-method conda, `python` is the rule's environment's.
envvars:
    "PATH",


os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
SALTATION = "python -m saltation.cli"

# What the results depend on besides the inputs (saltation.study_config.fingerprint): a
# changed default or a new version reruns the jobs it affects.
_RESOLVED = resolve_parameters(config["parameters"])


def fingerprint(names=None):
    return run_fingerprint(config["parameters"], names)


# MPI ranks per run (`saltation run --ranks`): the run rules take that many cores (threads)
# and, on SLURM, that many tasks of one core each
RANKS = int(config.get("ranks", 1))

# the runs' options besides their parameters: the checkpoint interval (the command line's
# default unless the config sets one) and the ranks; one param, `checkpoints`, whose value
# for one rank is what it always was (a changed param reruns a finished job)
CHECKPOINTS = " ".join(
    (["--checkpoint-interval %r" % config["checkpoint_interval"]]
     if "checkpoint_interval" in config else []) + ([f"--ranks {RANKS}"] if RANKS > 1 else []))

# a dump per run only when asked and with a dump interval
DUMPS = bool(config["dump"]) and _RESOLVED["dump_interval"] > 0

THETAS = [theta_label(t) for t in config["thetas"]]
SCENES = config["scenes"]
SEEDS = [int(s) for s in config["seeds"]]
CONT = config.get("continuation")
CONT_THETAS = [theta_label(t) for t in CONT["thetas"]] if CONT else []
STRONG = config.get("strong_wind")
# the strong-wind run's own bed depth (saltation.study_config.STRONG_WIND_GRAINS)
STRONG_GRAINS = {"n_grains": STRONG["n_grains"]} if STRONG else {}
LIFE = config.get("lifetime")
LIFE_THETAS = [theta_label(t) for t in LIFE["thetas"]] if LIFE else []


def set_args(names=None, **over):
    """--set options for the parameters of the config (all, or only `names`), with the
    rule's own values ``over`` in place of the config's (each name once: `saltation`
    refuses a name given twice)."""
    items = {k: v for k, v in config["parameters"].items() if names is None or k in names}
    return " ".join(f"--set {k}={v}" for k, v in (items | over).items())




def all_runs():
    return expand("results/runs/{scene}/theta{theta}/seed{seed}.h5",
                  scene=SCENES, theta=THETAS, seed=SEEDS)


def continuation_runs():
    if not CONT:
        return []
    return expand("results/continuation/{scene}/theta{theta}/seed{seed}.h5",
                  scene=CONT["scene"], theta=CONT_THETAS, seed=SEEDS)


def continuation_start(wildcards):
    """Final state the continuation run at theta starts from: the run one step up."""
    i = CONT_THETAS.index(wildcards.theta)
    if i == 0:
        prev = theta_label(CONT["from_theta"])
        return f"results/runs/{wildcards.scene}/theta{prev}/seed{wildcards.seed}.final.data"
    prev = CONT_THETAS[i - 1]
    return f"results/continuation/{wildcards.scene}/theta{prev}/seed{wildcards.seed}.final.data"


def lifetime_runs():
    if not LIFE:
        return []
    return expand("results/lifetime/{scene}/theta{theta}/seed{seed}.h5",
                  scene=LIFE["scene"], theta=LIFE_THETAS, seed=SEEDS)


def lifetime_start(wildcards):
    """The saturated state a lifetime run continues: its seed's from-rest run at
    lifetime/from_theta."""
    theta = theta_label(LIFE["from_theta"])
    return f"results/runs/{wildcards.scene}/theta{theta}/seed{wildcards.seed}.final.data"


def profile_files(scenes=None, seeds=None):
    """Per-run analyses of the from-rest runs (grain profiles only where there is a dump),
    of the given scenes and seeds (default: all of the config)."""
    return expand("results/profiles/{scene}/theta{theta}/seed{seed}.h5",
                  scene=SCENES if scenes is None else [s for s in scenes if s in SCENES],
                  theta=THETAS, seed=SEEDS if seeds is None else seeds)


def strong_files():
    return ["results/profiles/strong/seed1.h5"] if STRONG else []


FIGURES = ["fig1_snapshot", "fig2_flux_vs_time", "fig3_onset", "fig4_momentum_transfer",
           "fig5_wind_focus", "fig6_feedback", "fig7_field_comparison"]


def figure_outputs():
    names = [f for f in FIGURES if (f != "fig6_feedback" or STRONG)
             and (DUMPS or f != "fig1_snapshot")]
    return {n: f"results/figures/{n}.png" for n in names}
