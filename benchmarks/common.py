"""Shared pieces of the benchmarks: a saltating state, timing, markdown tables."""
from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs" / "benchmarks"
WORK = ROOT / "results" / "benchmarks_work"
CLI = [sys.executable, "-m", "saltation.cli"]


def sh(args, **kw):
    """Run the saltation command line; raise with its stderr on failure."""
    r = subprocess.run([*CLI, *map(str, args)], capture_output=True, text=True, **kw)
    if r.returncode:
        raise RuntimeError(f"{' '.join(map(str, args))} failed ({r.returncode}):\n{r.stderr}")
    return r


def timed_run(start, theta, duration, seed, out, sets=(), cont=True) -> dict:
    """One run without dumps or checkpoints from ``start`` (a bed, or with ``cont`` a
    continued state) and what it cost: {wall (s), simulated (s), dt (s)}."""
    sh(["run", "--bed", start, *(["--continue"] if cont else []), "--theta", theta,
        "--duration", duration, "--seed", seed, "--out", out, "--no-dump",
        "--checkpoint-interval", 0, "--quiet", *[a for s in sets for a in ("--set", s)]])
    with h5py.File(out) as h5:
        a = h5.attrs
        return {"wall": float(a["wall_time"]), "simulated": float(a["duration_simulated"]),
                "dt": float(a["dt"])}


def bed(seed=1, sets=()):
    """A settled bed (made once, reused)."""
    tag = "_".join(s.replace("=", "") for s in sets)
    out = WORK / f"bed_seed{seed}{'_' + tag if tag else ''}.data"
    if not out.exists():
        WORK.mkdir(parents=True, exist_ok=True)
        sh(["bed", "--seed", seed, "--out", out, "--quiet",
            *[a for s in sets for a in ("--set", s)]])
    return out


def saltating_state(theta=0.1, duration=0.4, seed=1, sets=()):
    """The final state of a run at theta (grains in flight), made once, reused; ``sets``
    are parameter overrides (NAME=VALUE) of the bed and the run."""
    tag = "_".join(s.replace("=", "") for s in sets)
    out = WORK / f"state_theta{theta}_seed{seed}{'_' + tag if tag else ''}.data"
    if not out.exists():
        b = bed(seed, sets)
        sh(["run", "--bed", b, "--theta", theta, "--duration", duration, "--seed", seed,
            "--out", out.with_suffix(".h5"), "--no-dump", "--final-state", out, "--quiet",
            *[a for s in sets for a in ("--set", s)]])
    return out


class Timer:
    def __enter__(self):
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *exc):
        self.s = time.perf_counter() - self.t0


def median(xs):
    return statistics.median(xs)


def table(header, rows):
    """A markdown table: header names and rows of already formatted strings."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def write_doc(name, title, command, body):
    """docs/benchmarks/<name>.md with the command that produced it."""
    DOCS.mkdir(parents=True, exist_ok=True)
    from saltation.provenance import versions

    v = versions()
    text = (f"# {title}\n\nProduced by `{command}` on {time.strftime('%Y-%m-%d')} "
            f"(saltation {v['saltation']}, LAMMPS {v['lammps']}; one core of the 2-core "
            f"development machine; timings are medians of repeats run side by side).\n\n{body}\n")
    (DOCS / f"{name}.md").write_text(text)
    print(text)
