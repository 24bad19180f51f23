#!/usr/bin/env bash
# A throwaway PostgreSQL server on 127.0.0.1 for the distributed-study tests, from Debian's
# `postgresql` package (installed with apt-get when missing and running as root).
#
#   source .ci/postgres.sh
#   pg_start    # fresh cluster in a temp folder on a free port; exports UAVSPEC_TEST_POSTGRES_URL
#   ...
#   pg_stop     # stops the server and deletes the folder
#
# The cluster trusts local (Unix-socket, in the temp folder) connections of its superuser and
# asks every TCP client for a password; it listens on the loopback interface only.

pg_bin_dir() {
    ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1
}

pg_install() {
    if [ -n "$(pg_bin_dir)" ]; then
        return 0
    fi
    if [ "$(id -u)" != 0 ]; then
        echo "postgres.sh: PostgreSQL is not installed (apt-get install postgresql as root)" >&2
        return 1
    fi
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >/dev/null
}

_pg_as_owner() {
    if [ "$(id -u)" = 0 ]; then
        runuser -u postgres -- "$@"
    else
        "$@"
    fi
}

_pg_free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

pg_start() {
    pg_install || return 1
    local bin password
    bin="$(pg_bin_dir)"
    PG_DIR="$(mktemp -d "${TMPDIR:-/tmp}/uavspec-pg.XXXXXX")"
    PG_PORT="$(_pg_free_port)"
    password="$(python3 -c 'import secrets; print(secrets.token_hex(16))')"
    if [ "$(id -u)" = 0 ]; then
        chown postgres: "$PG_DIR"
    fi
    _pg_as_owner "$bin/initdb" -D "$PG_DIR/data" -U postgres -E UTF8 \
        --auth-local=trust --auth-host=scram-sha-256 >"$PG_DIR/initdb.log" || return 1
    _pg_as_owner "$bin/pg_ctl" -D "$PG_DIR/data" -l "$PG_DIR/server.log" -w -t 60 \
        -o "-c listen_addresses=127.0.0.1 -p $PG_PORT -k $PG_DIR" start >/dev/null || {
        cat "$PG_DIR/server.log" >&2
        return 1
    }
    _pg_as_owner "$bin/psql" -h "$PG_DIR" -p "$PG_PORT" -U postgres -q -v ON_ERROR_STOP=1 \
        -c "CREATE ROLE uavspec LOGIN PASSWORD '$password'" \
        -c "CREATE DATABASE uavspec OWNER uavspec" || return 1
    export UAVSPEC_TEST_POSTGRES_URL="postgresql://uavspec:$password@127.0.0.1:$PG_PORT/uavspec"
    echo "postgres.sh: PostgreSQL on 127.0.0.1:$PG_PORT (data in $PG_DIR)"
}

pg_stop() {
    if [ -z "${PG_DIR:-}" ] || [ ! -d "$PG_DIR" ]; then
        return 0
    fi
    _pg_as_owner "$(pg_bin_dir)/pg_ctl" -D "$PG_DIR/data" -m fast -w stop >/dev/null 2>&1 || true
    rm -rf "$PG_DIR"
    unset PG_DIR PG_PORT UAVSPEC_TEST_POSTGRES_URL
}
