# Configuration checked before any job starts, and the list of runs.
import sys

from saltation.study_config import theta_label, validate

# the command line of this Python environment (no need for it to be on PATH)
SALTATION = f"{sys.executable} -m saltation.cli"

validate(config)

THETAS = [theta_label(t) for t in config["thetas"]]
SCENES = config["scenes"]
SEEDS = [int(s) for s in config["seeds"]]


def set_args(names=None):
    """--set options for the parameters of the config (all, or only `names`)."""
    items = config["parameters"].items()
    return " ".join(f"--set {k}={v}" for k, v in items if names is None or k in names)


# parameters that change the bed itself (a bed is reused by every theta and scene)
BED_PARAMETERS = {"n_grains", "diameter", "diameter_spread", "diameter_cutoff",
                  "grain_density", "box_width", "box_height", "contact_model", "restitution",
                  "restitution_wall", "contact_time", "dt_fraction", "friction", "neighbor_skin",
                  "gravity", "bed_speed_tolerance", "bed_max_time"}


def all_runs():
    return expand("results/runs/{scene}/theta{theta}/seed{seed}.h5",
                  scene=SCENES, theta=THETAS, seed=SEEDS)
