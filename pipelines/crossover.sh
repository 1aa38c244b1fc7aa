#!/usr/bin/env bash
# The crossover length L* of each shear curve (gran-crossover, one curve at a time:
# a curve whose best L* lies at the end of its scales has no crossover inside the
# data, and gets found = 0 instead of stopping the whole table).
# usage: crossover.sh BIN COLUMN MEAN...   writes: eps1 Lstar Lstar_err found
set -euo pipefail
bin=$1 y=$2
shift 2
echo "# eps1 Lstar Lstar_err found"
for f in "$@"; do
    if row=$("$bin/gran-crossover" --y "$y" -q "$f" 2>/dev/null); then
        echo "$row" | awk '/^#/ { for (i = 2; i <= NF; i++) c[$i] = i - 1; next }
            NF { print $c["eps1"], $c["Lstar"], $c["Lstar_err"], 1 }'
    else
        awk '/^#/ { for (i = 2; i <= NF; i++) c[$i] = i - 1; next } NF { print $c["eps1"], 0, 0, 0; exit }' "$f"
    fi
done
