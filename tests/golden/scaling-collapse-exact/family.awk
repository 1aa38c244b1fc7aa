# The exact family of issue 25 on the project's grid: y = L^-rho (1 + (L Delta^nu)^rho),
# eight stages Delta = 0.9 ... 0.05 below ec = 0.03, L = 66.7 / 2^k (k = 0 ... 8) and a
# mesh row at L = 0.2 (W = 0), errors rel * y. kind: plain, halves (the four stages nearest
# ec times L^-0.15: two halves with different rho) or kink (those stages times (L/4)^0.3
# beyond L = 4).
# usage: awk -v rho=R -v nu=V -v rel=E [-v kind=K] -f family.awk
BEGIN {
    split("0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05", D, " ")
    print "# level W L y y_err eps1"
    for (s = 1; s <= 8; s++) {
        d = D[s]; e = 0.03 * (1 - d)
        for (k = 9; k >= 0; k--) {
            L = k == 9 ? 0.2 : 66.7 / 2 ^ k; W = k == 9 ? 0 : L
            y = L ^ -rho * (1 + (L * d ^ nu) ^ rho)
            if (kind == "halves" && d <= 0.3) y *= L ^ -0.15
            if (kind == "kink" && d <= 0.3 && L > 4) y *= (L / 4) ^ 0.3
            printf "%d %.12g %.12g %.12g %.12g %.12g\n", k, W, L, y, rel * y, e
        }
    }
}
