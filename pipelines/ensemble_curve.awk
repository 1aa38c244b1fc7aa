# Ensemble mean of gran-biaxial curve tables (columns looked up by name), and the
# stages measured on it: eps_cv (maximum of epsv) and eps_peak (maximum of tau).
# usage: awk -v de=DEPS -v smooth=H -v mean=MEANFILE -f ensemble_curve.awk CURVE...
#   de      the curves' output interval in eps1 (rows are binned by round(eps1/de))
#   smooth  half width in eps1 of the running mean applied before locating maxima
# Writes MEANFILE: eps1 epsv epsv_err tau tau_err n (standard errors over samples,
# bins present in every curve only). Prints "key value err" lines: eps_cv,
# eps_peak, epsv_max, tau_peak, nsamp; value from the smoothed mean curve, err the
# standard error of the same estimate made on each sample's own smoothed curve.
function fail(msg) { print "ensemble_curve: " msg > "/dev/stderr"; bad = 1; exit 1 }
FNR == 1 { nf++; hdr = ""; delete col }
/^#/ { hdr = $0; next }
NF == 0 { next }
{
    if (!(1 in col)) {
        n = split(substr(hdr, 2), h, " ")
        for (i = 1; i <= n; i++) col[i] = h[i]
        ce = ct = cv = 0
        for (i = 1; i <= n; i++) {
            if (h[i] == "eps1") ce = i; else if (h[i] == "epsv") cv = i; else if (h[i] == "tau") ct = i
        }
        if (!ce || !cv || !ct) fail(FILENAME ": missing column eps1, epsv or tau")
    }
    k = int($ce / de + 0.5)
    if ((nf, k) in seen) next
    seen[nf, k] = 1
    cnt[k]++; se[k] += $ce
    V[nf, k] = $cv; T[nf, k] = $ct
    if (k > kmax) kmax = k
}
function smooth_max(f, arr,    k, j, s, m, best, bk, w) {
    # arr: "v" or "t"; f: file index or 0 for the mean. Returns the eps1 of the maximum.
    w = int(smooth / de + 0.5); best = -1e300; bk = -1
    for (k = 0; k <= kmax; k++) {
        if (cnt[k] != nf) continue
        s = 0; m = 0
        for (j = k - w; j <= k + w; j++) {
            if (!(j in cnt) || cnt[j] != nf) continue
            s += value(f, arr, j); m++
        }
        if (s / m > best) { best = s / m; bk = k }
    }
    bestval = best
    return bk
}
function value(f, arr, k,    i, s) {
    if (f > 0) return arr == "v" ? V[f, k] : T[f, k]
    s = 0
    for (i = 1; i <= nf; i++) s += (arr == "v" ? V[i, k] : T[i, k])
    return s / nf
}
function stderr_of(arr, n,    i, m, s) {
    if (n < 2) return 0
    m = 0; for (i = 1; i <= n; i++) m += arr[i]; m /= n
    s = 0; for (i = 1; i <= n; i++) s += (arr[i] - m) ^ 2
    return sqrt(s / (n - 1) / n)
}
END {
    if (bad) exit 1
    if (nf == 0) fail("no curve given")
    print "# eps1 epsv epsv_err tau tau_err n" > mean
    rows = 0; klast = -1
    for (k = 0; k <= kmax; k++) {
        if (cnt[k] != nf) continue
        for (i = 1; i <= nf; i++) { a[i] = V[i, k]; b[i] = T[i, k] }
        printf "%.10g %.10g %.6g %.10g %.6g %d\n", se[k] / nf, value(0, "v", k), stderr_of(a, nf), \
            value(0, "t", k), stderr_of(b, nf), nf > mean
        rows++; klast = k
    }
    close(mean)
    if (rows < 3) fail("fewer than 3 common rows in the curves")
    kv = smooth_max(0, "v"); vmax = bestval
    kt = smooth_max(0, "t"); tmax = bestval
    # A maximum in the last smoothing half-width was not passed yet.
    wlast = int(smooth / de + 0.5)
    if (kv >= klast - wlast) fail("epsv has no maximum before eps1 = " se[klast] / nf "; run the curves further")
    if (kt >= klast - wlast) fail("tau has no peak before eps1 = " se[klast] / nf "; run the curves further")
    for (i = 1; i <= nf; i++) { ev[i] = smooth_max(i, "v") * de; et[i] = smooth_max(i, "t") * de }
    printf "eps_cv %.6g %.3g\n", se[kv] / nf, stderr_of(ev, nf)
    printf "eps_peak %.6g %.3g\n", se[kt] / nf, stderr_of(et, nf)
    printf "epsv_max %.6g 0\n", vmax
    printf "tau_peak %.6g 0\n", tmax
    printf "nsamp %d 0\n", nf
}
