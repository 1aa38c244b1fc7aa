#!/usr/bin/env bash
# Regenerates the synthetic ensemble in this folder: scale tables as gran-cg writes
# them (level W L ncells div shear; the mesh row first, level -1, W = 0) for 6 samples
# at 6 strains, from a planted collapse
#   X(L, eps1) = A L^-rho H(L Delta^nu / l),  H(x) = (1 + x^(4 rho))^(1/4),  Delta = (ec - eps1)/ec
# with shear: rho 0.6, nu 1.0; div: rho 0.4, nu 1.5; ec 0.03, l = 10; eps1 = 0.032 lies
# beyond ec (a saturated curve, plateau only). Sample noise: log-normal, standard
# deviation 0.25/sqrt(ncells) + 0.01. One stream of a Park-Miller generator written out
# below feeds every file, so every awk gives the same files.
set -euo pipefail
cd "$(dirname "$0")"
awk 'function rnd() { seed = (seed * 16807) % 2147483647; return seed / 2147483647 }
  function gauss(  u1, u2) { u1 = rnd(); u2 = rnd(); return sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2) }
  function X(L, rho, nu, A, eps,  d, x) {
    d = (0.03 - eps) / 0.03; if (d < 0.02) d = 0.02
    x = L * d^nu / 10; return A * L^(-rho) * (1 + x^(4 * rho))^0.25 }
  BEGIN {
    seed = 20261212
    ne = split("0.005 0.01 0.015 0.02 0.025 0.032", strains, " ")
    for (i = 1; i <= ne; i++) for (s = 1; s <= 6; s++) {
      eps = strains[i]; f = "cg-" eps "-s" s ".txt"
      Lx = 180 * (1 + 0.01 * gauss())
      printf "# cell %.6g %.6g\n# level W L ncells div shear\n", Lx, Lx > f
      for (k = -1; k <= 7; k++) {
        if (k >= 0) { W = Lx / 2^k; L = W * (1 + 0.002 * gauss()); n = 4^k }
        else { W = 0; L = 1.05 * (1 + 0.002 * gauss()); n = 60000 }
        sig = 0.25 / sqrt(n) + 0.01
        div = X(L, 0.4, 1.5, 2e-6, eps) * exp(sig * gauss())
        shear = X(L, 0.6, 1.0, 5e-6, eps) * exp(sig * gauss())
        printf "%d %.6g %.6g %d %.6g %.6g\n", k, W, L, n, div, shear > f
      }
      close(f)
    }
  }'
