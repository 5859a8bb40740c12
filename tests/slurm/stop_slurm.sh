#!/usr/bin/env bash
# Stop the single-node SLURM of tests/slurm/start_slurm.sh: cancel its jobs, stop slurmd and
# slurmctld (and munged if start_slurm.sh started it), remove the /etc/slurm/slurm.conf link.
# Safe to run when nothing is running. Logs stay in $SALTATION_SLURM_DIR unless --purge.
set -uo pipefail

DIR=${SALTATION_SLURM_DIR:-/tmp/saltation-slurm}
CONF=$DIR/slurm.conf
ETC_CONF=/etc/slurm/slurm.conf

say() { echo "stop_slurm: $*"; }

stop_pidfile() {   # name pidfile
    local pid
    [ -s "$2" ] || return 0
    pid=$(cat "$2")
    if kill -0 "$pid" 2>/dev/null; then
        say "stopping $1 (pid $pid)"
        kill "$pid"
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        if kill -0 "$pid" 2>/dev/null; then
            say "$1 still running after 10 s, killing it"
            kill -9 "$pid" 2>/dev/null || true
        fi
    fi
    rm -f "$2"
}

if [ -f "$CONF" ] && command -v scancel >/dev/null; then
    SLURM_CONF=$CONF timeout 10 scancel --full --quiet --state=PENDING 2>/dev/null || true
    SLURM_CONF=$CONF timeout 10 scancel --full --quiet --state=RUNNING 2>/dev/null || true
fi
stop_pidfile slurmd "$DIR/slurmd.pid"
stop_pidfile slurmctld "$DIR/slurmctld.pid"
if [ -e "$DIR/munged.started-here" ]; then
    stop_pidfile munged /run/munge/munged.pid
    rm -f "$DIR/munged.started-here"
fi
if [ -L "$ETC_CONF" ] && [ "$(readlink "$ETC_CONF")" = "$CONF" ]; then
    rm -f "$ETC_CONF"
fi
if [ "${1:-}" = "--purge" ]; then
    rm -rf "$DIR"
    say "removed $DIR"
fi
say "SLURM stopped"
