# Shear-band width from a gran-cg map (cx cy L div shear at one level). In a
# periodic cell a straight band follows a lattice direction: the coordinate
# s = frac(p (x - x0)/Lx + q (y - y0)/Ly) is constant along it for some small
# integers (p, q). For each candidate (p, q) (those of a biaxial band, between about
# 27 and 63 degrees from the axes) the map's shear is averaged in bins of
# s (twice as many as the map has cells per side); the direction whose profile has
# the largest variance is the band's. Its width is the full width at half maximum
# of the profile's peak above the median (linear interpolation at the edges),
# converted to a length with the spacing
# 1/|grad s| = 1/sqrt((p/Lx)^2 + (q/Ly)^2).
# Prints: width W p P q Q bin B (lengths in the map's units).
# usage: awk -v level=K [-v cell="Lx Ly" -v origin="x0 y0"] -f band.awk MAP
function frac(v) { v = v - int(v); return v < 0 ? v + 1 : v }
/^# cellsize / { cwx = $3; cwy = $4; next }
/^# cell / { lx = $3; ly = $4; next }
/^# origin / { x0 = $3; y0 = $4; haveo = 1; next }
/^#/ { hdr = $0; next }
NF == 0 { next }
{
    if (!("cx" in c)) {
        n = split(substr(hdr, 2), h, " ")
        for (i = 1; i <= n; i++) c[h[i]] = i
        if (!("cx" in c) || !("cy" in c) || !("shear" in c)) { print "band: missing column cx, cy or shear" > "/dev/stderr"; bad = 1; exit 1 }
    }
    m++; X[m] = $c["cx"]; Y[m] = $c["cy"]; S[m] = $c["shear"]
    if (m == 1 || X[m] < xmin) xmin = X[m]; if (m == 1 || X[m] > xmax) xmax = X[m]
    if (m == 1 || Y[m] < ymin) ymin = Y[m]; if (m == 1 || Y[m] > ymax) ymax = Y[m]
}
END {
    if (bad) exit 1
    if (m < 4) { print "band: map has fewer than 4 cells" > "/dev/stderr"; exit 1 }
    if (cell != "") { split(cell, t, " "); lx = t[1]; ly = t[2] }
    if (origin != "") { split(origin, t, " "); x0 = t[1]; y0 = t[2]; haveo = 1 }
    nc = 2 ^ level
    if (cwx != "" && lx == "") { lx = cwx * nc; ly = cwy * nc }
    if (lx == "") { lx = (xmax - xmin) * nc / (nc - 1); ly = (ymax - ymin) * nc / (nc - 1) }
    if (!haveo) { x0 = xmin - lx / nc / 2; y0 = ymin - ly / nc / 2 }
    nb = 2 * nc
    # Directions a biaxial shear band can take: about 45 degrees from the axes,
    # (1, +-1), or steeper and shallower, (1, +-2) and (2, +-1).
    np = split("1 1 1 1 2 2", P, " "); split("1 -1 2 -2 1 -1", Q, " ")
    best = -1
    for (d = 1; d <= np; d++) {
        for (b = 0; b < nb; b++) { sum[b] = 0; cnt[b] = 0 }
        for (i = 1; i <= m; i++) {
            b = int(frac(P[d] * (X[i] - x0) / lx + Q[d] * (Y[i] - y0) / ly) * nb); if (b >= nb) b = nb - 1
            sum[b] += S[i]; cnt[b]++
        }
        mu = 0; k = 0
        for (b = 0; b < nb; b++) if (cnt[b]) { prof[d, b] = sum[b] / cnt[b]; mu += prof[d, b]; k++ } else prof[d, b] = ""
        mu /= k; var = 0
        for (b = 0; b < nb; b++) if (prof[d, b] != "") var += (prof[d, b] - mu) ^ 2
        var /= k
        if (var > best) { best = var; bd = d }
    }
    # Profile of the chosen direction; empty bins take the mean of their neighbours.
    for (b = 0; b < nb; b++) pr[b] = prof[bd, b]
    for (b = 0; b < nb; b++) if (pr[b] == "") pr[b] = (prof[bd, (b + nb - 1) % nb] + prof[bd, (b + 1) % nb]) / 2
    for (b = 0; b < nb; b++) srt[b + 1] = pr[b]
    for (i = 2; i <= nb; i++) for (j = i; j > 1 && srt[j] < srt[j - 1]; j--) { tt = srt[j]; srt[j] = srt[j - 1]; srt[j - 1] = tt }
    med = nb % 2 ? srt[(nb + 1) / 2] : (srt[nb / 2] + srt[nb / 2 + 1]) / 2
    bmax = 0; for (b = 1; b < nb; b++) if (pr[b] > pr[bmax]) bmax = b
    half = med + (pr[bmax] - med) / 2
    # Walk out from the peak on both sides (periodic) to the half-maximum crossings.
    w = 0
    for (side = -1; side <= 1; side += 2) {
        b = bmax
        for (step = 1; step < nb; step++) {
            nbk = (b + side + nb) % nb
            if (pr[nbk] < half) { w += (pr[b] - half) / (pr[b] - pr[nbk]); break }
            w += 1; b = nbk
        }
    }
    spacing = 1 / sqrt((P[bd] / lx) ^ 2 + (Q[bd] / ly) ^ 2)
    printf "width %.6g p %d q %d bin %.6g\n", w * spacing / nb, P[bd], Q[bd], spacing / nb
}
