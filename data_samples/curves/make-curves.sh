#!/usr/bin/env bash
# Synthetic gran-biaxial curve tables for the gran-curve cases: five samples with
# epsv = 0.002 sin(pi eps1 / (2 c)) (maximum at c) and tau = 2 x e^(1 - x), x = eps1 / p
# (peak at p), c and p shifted per sample, plus a small deterministic wiggle.
# usage: bash make-curves.sh   (writes s1.txt ... s5.txt here)
set -euo pipefail
cd "$(dirname "$0")"
for s in 1 2 3 4 5; do
    awk -v s="$s" 'BEGIN {
        c = 0.0030 + 0.0001 * (s - 3); p = 0.0072 + 0.0003 * ((s * 7) % 5 - 2)
        print "# step time eps1 eps2 epsv sigma1 sigma2 tau coord sliding ke"
        for (k = 0; k <= 120; k++) {
            e = k * 1e-4 + s * 1e-9; x = e / p
            v = 0.002 * sin(3.14159265358979 * e / (2 * c)) + 2e-6 * sin(1e4 * e * s)
            t = 2 * x * exp(1 - x) + 0.01 * sin(3e3 * e + s)
            printf "%d %d %.10g 0 %.10g %.6g 1 %.10g 4 0.1 0\n", 100 * k, 100 * k, e, v, 1 + t, t
        } }' > "s$s.txt"
done
