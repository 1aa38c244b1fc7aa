# Multi-scale curves normalised by their mesh-scale row, for gnuplot: one block per
# input table (gran-mean output, columns by name), blocks separated by two blank
# lines, rows sorted by L. Columns: L/lunit  y/y_mesh  yerr/y_mesh  eps1
# usage: awk -v y=div|shear [-v lunit=DMAX] -f norm.awk MEAN...
function flush(   i, j, t, y0) {
    if (nr == 0) return
    y0 = ""
    for (i = 1; i <= nr; i++) if (Wv[i] == 0) y0 = Y[i]
    if (y0 == "" || y0 == 0) { print "norm: " prev ": no usable mesh row (W = 0)" > "/dev/stderr"; exit 1 }
    for (i = 2; i <= nr; i++) for (j = i; j > 1 && L[j] < L[j - 1]; j--) {
        t = L[j]; L[j] = L[j - 1]; L[j - 1] = t; t = Y[j]; Y[j] = Y[j - 1]; Y[j - 1] = t
        t = E[j]; E[j] = E[j - 1]; E[j - 1] = t; t = Wv[j]; Wv[j] = Wv[j - 1]; Wv[j - 1] = t
    }
    if (blocks++) printf "\n\n"
    printf "# %s eps1 %s\n", prev, eps
    for (i = 1; i <= nr; i++) printf "%.8g %.8g %.8g %s\n", L[i] / lunit, Y[i] / y0, E[i] / y0, eps
    nr = 0
}
BEGIN { if (lunit == "") lunit = 1 }
FNR == 1 { flush(); prev = FILENAME; delete c }
/^#/ { hdr = $0; next }
NF == 0 { next }
{
    if (!("L" in c)) {
        n = split(substr(hdr, 2), h, " ")
        for (i = 1; i <= n; i++) c[h[i]] = i
        if (!("L" in c) || !(y in c) || !("W" in c)) { print "norm: " FILENAME ": missing column L, W or " y > "/dev/stderr"; exit 1 }
    }
    nr++; L[nr] = $c["L"]; Y[nr] = $c[y]; Wv[nr] = $c["W"]
    E[nr] = ((y "_err") in c) ? $c[y "_err"] : 0
    eps = ("eps1" in c) ? $c["eps1"] : 0
}
END { flush() }
