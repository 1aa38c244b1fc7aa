# A gran-cg map (cx cy ... at level K, "# cellsize Wx Wy") as the full 2^K x 2^K
# grid for gnuplot's `with image`: columns x y dx dy value (the cell's centre, half
# widths, the field), rows in scan order (x fastest); an empty cell (no triangle's
# centroid in it) has the value NaN, which the image leaves transparent. Without
# a cellsize line the cell is found from cx cy on the 2^K x 2^K grid of the cell.
# usage: awk -v level=K -v field=div|shear -f map.awk MAP
/^# cellsize / { cwx = $3; cwy = $4; next }
/^# cell / { lx = $3; ly = $4; next }
/^# origin / { x0 = $3; y0 = $4; haveo = 1; next }
/^#/ { hdr = $0; next }
NF == 0 { next }
{
    if (!("cx" in c)) {
        n = split(substr(hdr, 2), h, " ")
        for (i = 1; i <= n; i++) c[h[i]] = i
        if (!("cx" in c) || !("cy" in c) || !(field in c)) { print "map: missing column cx, cy or " field > "/dev/stderr"; bad = 1; exit 1 }
    }
    m++; X[m] = $c["cx"]; Y[m] = $c["cy"]; V[m] = $c[field]
    if (m == 1 || X[m] < xmin) xmin = X[m]; if (m == 1 || X[m] > xmax) xmax = X[m]
    if (m == 1 || Y[m] < ymin) ymin = Y[m]; if (m == 1 || Y[m] > ymax) ymax = Y[m]
}
END {
    if (bad) exit 1
    nc = 2 ^ level
    if (cwx != "" && lx == "") { lx = cwx * nc; ly = cwy * nc }
    if (lx == "") { lx = (xmax - xmin) * nc / (nc - 1); ly = (ymax - ymin) * nc / (nc - 1) }
    if (!haveo) { x0 = xmin - lx / nc / 2; y0 = ymin - ly / nc / 2 }
    wx = lx / nc; wy = ly / nc
    print "# cell " lx " " ly
    print "# origin " x0 " " y0
    print "# empty " nc * nc - m
    print "# x y dx dy " field
    for (i = 1; i <= m; i++) {
        ix = int((X[i] - x0) / wx); iy = int((Y[i] - y0) / wy)
        if (ix >= nc) ix = nc - 1; if (iy >= nc) iy = nc - 1
        G[ix, iy] = V[i]
    }
    for (iy = 0; iy < nc; iy++)
        for (ix = 0; ix < nc; ix++)
            printf "%.8g %.8g %.8g %.8g %s\n", x0 + (ix + 0.5) * wx, y0 + (iy + 0.5) * wy, wx / 2, wy / 2,
                ((ix, iy) in G) ? sprintf("%.8g", G[ix, iy]) : "NaN"
}
