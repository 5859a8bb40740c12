"""Command line: ``saltation bed``, ``run``, ``movie``, ``check`` (a study config), ``params``.

Exit codes: 0 success, 2 bad input or outputs that cannot be written (nothing written),
3 numerically unstable run, 130 / 143 stopped by SIGINT (Ctrl-C) / SIGTERM (earlier
outputs untouched, the last checkpoint kept).
"""
from __future__ import annotations

import argparse
import sys

from saltation import parameters
from saltation.checkpoint import DEFAULT_INTERVAL
from saltation.interrupt import Interrupted
from saltation.parameters import exits_on_bad_input


class _Once(argparse.Action):
    """An option that takes one value: given twice, which was meant cannot be told (argparse
    would keep the last without a word), so it is refused."""

    def __call__(self, parser, namespace, values, option_string=None):
        if getattr(namespace, "_given", None) is None:
            namespace._given = set()
        if self.dest in namespace._given:
            raise parameters.ConfigError(f"{option_string} is given twice ({option_string} "
                                         f"{getattr(namespace, self.dest)} and "
                                         f"{option_string} {values}): give it once")
        namespace._given.add(self.dest)
        setattr(namespace, self.dest, values)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="saltation", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)

    b = sub.add_parser("bed", help="pour and settle a bed of grains (a LAMMPS data file)")
    b.add_argument("--seed", action=_Once, type=int, required=True,
                   help="random seed of sizes and positions")
    b.add_argument("--out", action=_Once, required=True, help="data file to write (plus OUT.json)")
    b.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="override a parameter (see `saltation params`)")
    b.add_argument("--quiet", action="store_true")

    r = sub.add_parser("run", help="run saltation on a bed at one Shields number")
    r.add_argument("--bed", action=_Once, required=True, help="bed data file from `saltation bed`")
    g = r.add_mutually_exclusive_group(required=True)
    g.add_argument("--theta", action=_Once, type=float, help="Shields number u*^2/((s-1) g D)")
    g.add_argument("--u-star", action=_Once, type=float, help="shear velocity u* (m/s)")
    r.add_argument("--scene", action=_Once, default="plain",
                   help="plain | perturb | lift (default plain)")
    r.add_argument("--duration", action=_Once, type=float, required=True,
                   help="physical time to simulate (s)")
    r.add_argument("--seed", action=_Once, type=int, required=True,
                   help="random seed (released grains, "
                   "perturbations)")
    r.add_argument("--out", action=_Once, required=True,
                   help="result file RUN.h5 (the dump is RUN.dump)")
    r.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="override a parameter (see `saltation params`)")
    r.add_argument("--no-dump", action="store_true", help="write no LAMMPS dump")
    r.add_argument("--final-state", action=_Once,
                   help="also write the final grains as a LAMMPS data file")
    r.add_argument("--continue", dest="cont", action="store_true",
                   help="continuation run: the bed is the --final-state of another run (grains "
                   "keep their velocities, none are released)")
    r.add_argument("--checkpoint-interval", action=_Once, type=float, metavar="T",
                   help="physical time (s) between checkpoints in OUT's folder RUN.checkpoint/ "
                   f"(default {DEFAULT_INTERVAL:g} s; 0: none; runs no longer than T write none)")
    r.add_argument("--resume", action="store_true",
                   help="go on from the last checkpoint of --out if there is one (else start "
                   "from the beginning); the result is that of an uninterrupted run")
    r.add_argument("--ranks", action=_Once, type=int, default=1, metavar="N",
                   help="run on N MPI ranks (LAMMPS's domain decomposition, under the MPI "
                   "wheel's mpiexec; default 1)")
    r.add_argument("--quiet", action="store_true")

    m = sub.add_parser("movie", help="a movie of a run from its dump: grains at true size "
                       "coloured by speed, the wind profile and the flux")
    m.add_argument("dump", help="the run's LAMMPS dump RUN.dump (RUN.h5 beside it)")
    m.add_argument("--out", action=_Once, required=True,
                   help="movie to write: .gif (Pillow) or .mp4 (ffmpeg)")
    m.add_argument("--fps", action=_Once, type=float, default=12.0,
                   help="frames per second (default 12)")
    m.add_argument("--every", action=_Once, type=int, default=1, help="use every n-th dump frame")
    m.add_argument("--window", action=_Once, type=float, nargs=2, metavar=("X0", "X1"),
                   help="show only x from X0 to X1 (in D)")
    m.add_argument("--top", action=_Once, type=float,
                   help="height shown, in D (default: where 99.9 %% of "
                   "the grains are, at least 20 D)")

    c = sub.add_parser("check", help="check a study config (the one Snakemake would read) "
                       "without running anything")
    c.add_argument("config", nargs="?", help="study config YAML, e.g. config/onset.yaml")
    c.add_argument("--keys", action="store_true",
                   help="print every key a study config takes (type, default, meaning)")

    pp = sub.add_parser("params", help="print the table of parameters (markdown)")
    pp.add_argument("--readme", action=_Once, metavar="FILE",
                    help="replace the parameter table in FILE (e.g. README.md) instead")
    return ap


def _ending(summary, p) -> str:
    if summary["settled"]:
        return f"transport died at t_s = {summary['settle_time']:.3f} s"
    if summary.get("stopped_precise"):
        return f"saturated flux known to {p['flux_precision']:.3g} (relative standard error)"
    return "transport alive at the end" if p["stop_when_settled"] else "ran to the end"


@exits_on_bad_input
def main(argv=None) -> int:
    raw = list(sys.argv[1:] if argv is None else argv)
    args = _parser().parse_args(argv)
    if args.command == "params":
        if args.readme:
            parameters.update_table_in(args.readme)
        else:
            print(parameters.markdown_table())
        return 0
    if args.command == "check":
        from saltation.study_config import keys_table, load_and_validate

        if args.keys:
            print(keys_table(), end="")
            return 0
        if args.config is None:
            raise parameters.ConfigError("give a study config to check (saltation check "
                                         "config/default.yaml), or --keys for its keys")

        config = load_and_validate(args.config)
        seeds = len(config["seeds"])
        runs = [f"{len(config['thetas']) * len(config['scenes']) * seeds} runs from rest"]
        for key, what in (("continuation", "stepped-down runs"),
                          ("lifetime", "lifetime runs")):
            if config.get(key):
                runs.append(f"{len(config[key]['thetas']) * seeds} {what}")
        if config.get("search") is not None:
            from saltation.analysis.survival.onset_search import settings

            s = settings(config)
            what = "from rest" if len(runs) == 1 else "of the saltating state"
            runs = [f"an adaptive onset search {what}: a coarse pass of {runs[-1]}, then "
                    f"rounds of {s['batch']} until theta_50's 95 % interval is at most "
                    f"{s['target_width']:g} wide, {s['min_runs']} - {s['max_runs']} runs"]
        print(f"{args.config}: a valid study config ({', '.join(runs)})")
        return 0
    if args.command == "movie":
        from saltation.analysis.run.movie import render_movie

        n = render_movie(args.dump, args.out, fps=args.fps, window=args.window,
                         every=args.every, top=args.top)
        print(f"wrote {args.out}: {n} frames at {args.fps:g} per second")
        return 0
    overrides = parameters.parse_assignments(args.set)
    if args.command == "bed":
        from saltation.bed import BedError, prepare_bed

        parameters.resolve(overrides)
        parameters.check_seed(args.seed)
        parameters.check_writable(args.out, "bed file")
        try:
            prepare_bed(args.out, args.seed, overrides, quiet=args.quiet)
        except BedError as exc:
            print(f"saltation: bed not made: {exc}", file=sys.stderr)
            return 3
        except Interrupted as exc:
            print(f"saltation: bed not made: {exc}", file=sys.stderr)
            return exc.exit_code
        return 0
    from saltation import mpi
    from saltation.simulation import check_run

    spec = check_run(args.bed, args.scene, args.duration, args.seed, args.out,
                     theta=args.theta, u_star=args.u_star, overrides=overrides,
                     dump=not args.no_dump, final_state=args.final_state,
                     release=not args.cont, checkpoint_interval=args.checkpoint_interval,
                     resume=args.resume, ranks=args.ranks)
    if args.ranks > 1 and not mpi.is_child():
        # checked once, here; the ranks go on under this process's lock on --out, which
        # waits for them through Ctrl-C (they stop themselves: interrupt.py)
        from saltation.atomic import exclusive_lock
        from saltation.interrupt import watch_signals

        with exclusive_lock(spec.out, "run"), watch_signals():
            return mpi.relaunch(raw, args.ranks)
    if mpi.is_child():
        try:
            return _run(spec, args, lead=mpi.rank() == 0)
        finally:
            mpi.finalize()
    return _run(spec, args, lead=True)


def _run(spec, args, lead: bool) -> int:
    """Run ``spec`` and print its last line (from the lead rank only)."""
    from saltation.simulation import RunError, run

    try:
        summary = run(spec, quiet=args.quiet)
    except RunError as exc:
        if lead:
            print(f"saltation: run stopped: {exc} (its LAMMPS log: "
                  f"{spec.out.with_suffix('.lammps.log.partial')})", file=sys.stderr)
        return 3
    except Interrupted as exc:
        if lead:
            print(f"\nsaltation: run interrupted: {exc}", file=sys.stderr)
        return exc.exit_code
    except OSError as exc:  # the disk filled up, or a final rename failed
        print(f"saltation: run not saved: cannot write {exc.filename or spec.out}: "
              f"{exc.strerror}; the earlier outputs are untouched, and the last checkpoint "
              "(if any) is kept for --resume", file=sys.stderr)
        return 2
    if not lead:
        return 0
    h = summary["health"]
    print(f"wrote {spec.out}: theta = {spec.theta:.4g}, u* = {spec.u_star:.4g} m/s, "
          f"simulated {summary['duration_simulated']:.3f} s, "
          f"{_ending(summary, spec.p)}; saturated flux q~ = {summary['q_sat']:.4g} +- "
          f"{summary['q_sat_err']:.2g} ({summary['q_sat_kg_per_m_s']:.3g} +- "
          f"{summary['q_sat_kg_per_m_s_err']:.2g} kg/(m s)); "
          f"max overlap {h['max_overlap']:.3f} d, lid contact share {h['lid_contact_share']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
