"""Setting up the granular system in LAMMPS from resolved parameters (bed and runs)."""
from __future__ import annotations

from saltation import parameters, physics
from saltation.plugins import contact_plugin

# pair granular's tangential model and integrator of each contact variant (docs/model.md).
# With pair_backend=plugin, normal and letter run on the project's plugin instead.
#  normal:   no tangential force, no rotation (the letter's model)
#  viscous:  the dashpot also damps the tangential relative velocity (eta_t = eta_n),
#            with a Coulomb cap so high it never acts; no rotation
#  friction: tangential spring kt = 2/7 kn with Coulomb friction, grains rotate
TANGENTIAL = {
    "normal": "linear_nohistory 0.0 0.0",
    "viscous": "linear_nohistory 1.0 1.0e6",
    "friction": "linear_history {kt!r} 1.0 {mu!r}",
}
INTEGRATOR = {"normal": "nve", "viscous": "nve", "friction": "nve/sphere"}


def system_variables(p: dict, data_file: str, floor: bool = True, restart=None) -> dict:
    """The LAMMPS variables of lammps_inputs/system.lmp. ``floor``: the data file has
    floor grains (then no bottom wall is needed under them). ``restart``: a LAMMPS
    restart of the same grains, read instead of the data file."""
    cc = physics.contact_coefficients(p)
    model = p["contact_model"]
    plugin = parameters.uses_plugin(p)
    return {
        "data_file": str(data_file),
        "from_restart": 0 if restart is None else 1,
        "restart_file": "none" if restart is None else str(restart),
        "plugin": 1 if plugin else 0,
        "plugin_file": str(contact_plugin.library()) if plugin else "none",
        "law": "letter" if model == "letter" else "pair",
        "discrete": 1 if p["restitution_correction"] else 0,
        "margin": "auto",  # the plugin's short contact list (speed only; docs/model.md)
        "kn": cc.kn,
        "e_grain": cc.e_grain,
        "e_wall": cc.e_wall,
        "tangential": TANGENTIAL.get(model, "none").format(kt=cc.kt, mu=p["friction"]),
        "integrator": INTEGRATOR.get(model, "nve"),
        "dt": cc.dt,
        "skin": p["neighbor_skin"] * p["diameter"],
        # plugin: LAMMPS's neighbour bins as wide as the list's reach (the largest grain
        # plus the skin) instead of half of it: list builds 12-18 % faster (speed only)
        "binsize": (1.0 + p["diameter_cutoff"] * p["diameter_spread"] + p["neighbor_skin"])
        * p["diameter"],
        "gravity": p["gravity"],
        "lid_height": p["box_height"] * p["diameter"],
        "bottom_wall": 0 if floor else 1,
        "dimension": int(p["dimension"]),
    }


def mobile_views(lmp):
    """Fresh numpy views of the local atoms (LAMMPS re-sorts atoms: never cache them)."""
    n = lmp.extract_setting("nlocal")
    np_ = lmp.numpy
    return {
        "id": np_.extract_atom("id")[:n],
        "type": np_.extract_atom("type")[:n],
        "x": np_.extract_atom("x")[:n],
        "v": np_.extract_atom("v")[:n],
        "radius": np_.extract_atom("radius")[:n],
        "mass": np_.extract_atom("rmass")[:n],
    }
