# Saturation of the shear correlation length, from crossover.sh's table
# (eps1 Lstar Lstar_err found). L* grows as eps1 approaches eps_cs until it stops
# growing: the first stage whose L* is within the combined error of the largest
# L* (or, past that stage, has no crossover inside its scales at all) marks
# saturation; it and the later stages are "past saturation".
# Prints: Lsat value err (weighted mean of L* over the saturated stages that have
# one), max_eps E (midway between the last growing stage and the first saturated
# one, for gran-collapse --max-eps), saturated_from E (eps1 of the first saturated).
# At least MINFIT (default 3) stages are always kept for the fit.
BEGIN { if (minfit == "") minfit = 3 }
/^#/ { hdr = $0; next }
NF == 0 { next }
{
    if (!("Lstar" in c)) {
        n = split(substr(hdr, 2), h, " ")
        for (i = 1; i <= n; i++) c[h[i]] = i
        if (!("eps1" in c) || !("Lstar" in c)) { print "saturation: missing column eps1 or Lstar" > "/dev/stderr"; exit 1 }
    }
    m++; e[m] = $c["eps1"]; L[m] = $c["Lstar"]; s[m] = ("Lstar_err" in c) ? $c["Lstar_err"] : 0
    f[m] = ("found" in c) ? $c["found"] : 1
}
END {
    if (m == 0) { print "saturation: empty crossover table" > "/dev/stderr"; exit 1 }
    for (i = 2; i <= m; i++) for (j = i; j > 1 && e[j] < e[j - 1]; j--) {
        t = e[j]; e[j] = e[j - 1]; e[j - 1] = t; t = L[j]; L[j] = L[j - 1]; L[j - 1] = t
        t = s[j]; s[j] = s[j - 1]; s[j - 1] = t; t = f[j]; f[j] = f[j - 1]; f[j - 1] = t
    }
    imax = 0
    for (i = 1; i <= m; i++) if (f[i] && (!imax || L[i] > L[imax])) imax = i
    if (!imax) { print "saturation: no curve has a crossover" > "/dev/stderr"; exit 1 }
    for (k = 1; k <= m; k++) {
        if (f[k] && L[imax] - L[k] <= sqrt(s[k] ^ 2 + s[imax] ^ 2)) break
        if (!f[k] && k > imax) break
    }
    if (k <= minfit) k = minfit + 1
    if (k > m) {
        # Nothing saturates (beyond the fit's minimum): the largest L* is a lower bound.
        printf "Lsat %.6g %.3g\nmax_eps %.6g\nsaturated_from none\n", L[imax], s[imax], e[m] + 1
        exit 0
    }
    sw = 0; swl = 0; ns = 0
    for (i = k; i <= m; i++) if (f[i]) { w = s[i] > 0 ? 1 / s[i] ^ 2 : 1; sw += w; swl += w * L[i]; ns++ }
    if (ns == 0) { lsat = L[imax]; err = s[imax] }
    else {
        lsat = swl / sw
        # Error: the weighted mean's, or the scatter of the saturated values if larger.
        err = 0; for (i = k; i <= m; i++) if (f[i]) err += (L[i] - lsat) ^ 2
        err = ns > 1 ? sqrt(err / (ns - 1) / ns) : 0
        if (1 / sqrt(sw) > err) err = 1 / sqrt(sw)
    }
    printf "Lsat %.6g %.3g\nmax_eps %.6g\nsaturated_from %.6g\n", lsat, err, (e[k - 1] + e[k]) / 2, e[k]
}
