# Local runs: one LAMMPS run per core (parallelism across runs, not inside one).
cores: 2
keep-going: true
rerun-incomplete: true
printshellcmds: false
