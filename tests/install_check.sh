#!/usr/bin/env bash
# What mk/install.mk's install commands put in a prefix (make install-check installs
# into a temporary one): every tool is there and answers --version, its completion lists
# its options and loads in bash, and its man page (when help2man is installed) has its
# sections and options and renders with man.
#
#   tests/install_check.sh PREFIX TOOL...
set -euo pipefail
prefix=$1; shift
tmp=$(dirname "$prefix")
man=0
for t in "$@"; do
    "$prefix/bin/$t" --version | grep -q "^$t " || { echo "install: $t --version fails from the prefix" >&2; exit 1; }
    c="$prefix/share/bash-completion/completions/$t"
    grep -q -- "complete -o default -W \".*--help.*\" $t\$" "$c" || { echo "install: bad completion $c" >&2; exit 1; }
    bash -c "source '$c' && complete -p $t" >/dev/null || { echo "install: $c does not load in bash" >&2; exit 1; }
    if command -v help2man >/dev/null; then
        page="$prefix/share/man/man1/$t.1"
        grep -q '^\.SH OPTIONS' "$page" && grep -qF -- '\-\-help' "$page" ||
            { echo "install: man page $page lacks its sections or options" >&2; exit 1; }
        if command -v man >/dev/null; then
            MANWIDTH=80 man -l "$page" 2>/dev/null | grep -q "$t" || { echo "install: man -l $page does not render" >&2; exit 1; }
        fi
        man=$((man + 1))
    fi
done
echo "install: $# tools, $# completions, $man man pages into a fresh prefix"
