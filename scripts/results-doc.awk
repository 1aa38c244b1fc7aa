# scripts/results-doc.awk: the renderers of scripts/results-doc.sh (POSIX awk; mawk and gawk).
# One program, several modes (-v mode=...):
#   compare   FILES: single-setting summaries ("key value err kind"), one column each, plus
#             the method's values (-v ref=FILE, "key value note...") and -v names="a b"
#   multi     FILE: a study's summary ("setting key value err kind"): a headline table
#             (settings as rows) and a table of every key (keys as rows)
#   captions  TEMPLATE SUMMARY: each template line with {key} replaced by the rendered value
#   bench     FILE: a bench/results table file rendered as markdown tables and notes
#   headline  (reads nothing): see results-doc.sh
# Every value is rendered by cell(value, err, kind), the one place that decides how a kind
# is shown: an error kind as value ± err, a count as "n of m", a bound as "> v", a rejected
# fit as "rejected", an unconstrained parameter as "unconstrained" -- never value ± err for
# the last three, and never ± for a kind this file does not know.

function isnum(s) { return s ~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/ }
function esc(s) { gsub(/[|]/, "\\|", s); return s }
# A number without an error: four significant digits.
function num(v) { return isnum(v) ? sprintf("%.4g", v) : v }
# value ± err, both to the decimal of the error's second significant digit.
function pm(v, e,   s, mag, d) {
    s = sprintf("%.1e", e); mag = substr(s, index(s, "e") + 1) + 0
    d = 1 - mag; if (d < 0) d = 0
    return sprintf("%." d "f", v) " ± " sprintf("%." d "f", e)
}
# An error kind: each "+"-separated part one of the kinds pipelines/summary.sh documents.
function errkind(k,   n, p, i) {
    n = split(k, p, "+")
    for (i = 1; i <= n; i++)
        if (p[i] !~ /^(bootstrap|scatter|bin|fit|curvature|profile|birge)$/) return 0
    return 1
}
# The confidence of a bound, when the err column gives it as a small number of sigmas.
function sigmas(e) { return (isnum(e) && e + 0 > 0 && e + 0 <= 5 && e ~ /^[0-9]([.][0-9])?$/) ? " (" e "σ)" : "" }
function cell(v, e, k) {
    if (k == "unconstrained") return isnum(v) ? "unconstrained (fit at " num(v) ")" : "unconstrained"
    if (k == "rejected") return isnum(v) ? "rejected (optimum " num(v) ")" : "rejected"
    if (k == "lower-bound") return "> " num(v) sigmas(e)
    if (k == "upper-bound") return "< " num(v) sigmas(e)
    if (v == "none") return "none"
    if (k == "count") return isnum(e) ? v " of " e : v
    if (k == "none") return num(v)
    if (errkind(k)) return (isnum(v) && isnum(e) && e + 0 > 0) ? pm(v, e) : num(v)
    return num(v) " (" k ": " e ")"
}

# What a key is (known keys; any other key is shown by its name).
function label(key) {
    if (key in LABEL) return LABEL[key]
    return "`" key "`"
}
function labels() {
    LABEL["eps_cv"] = "ε_cv (maximum of ε_v)"
    LABEL["eps_peak"] = "ε_peak (peak of τ)"
    LABEL["rho_v"] = "ρ_v (divergence collapse)"
    LABEL["nu_v"] = "ν_v (divergence collapse)"
    LABEL["rho_s"] = "ρ_s (shear collapse)"
    LABEL["nu_s"] = "ν_s (shear collapse)"
    LABEL["eps_cs"] = "ε_cs (shear collapse)"
    LABEL["Lsat_over_Dmax"] = "L*_sat / D_max"
    LABEL["band_width_over_Dmax"] = "band width / D_max (maps at ε_cs)"
    LABEL["band_maps"] = "maps with a band"
    LABEL["band_below_resolution"] = "band widths below the map's resolution"
    LABEL["band_resolution_over_Dmax"] = "map resolution / D_max"
    LABEL["null_div_max_ratio"] = "null test, divergence at ε_cv: largest measured/reshuffled"
    LABEL["null_div_max_ratio_L_over_Dmax"] = "… at L / D_max"
    LABEL["null_div_onset_L_over_Dmax"] = "… above 1 by 2σ from L / D_max"
    LABEL["null_shear_max_ratio"] = "null test, shear at the peak: largest measured/reshuffled"
    LABEL["null_shear_max_ratio_L_over_Dmax"] = "… at L / D_max"
    LABEL["null_shear_onset_L_over_Dmax"] = "… above 1 by 2σ from L / D_max"
    LABEL["cell_over_Dmax"] = "cell edge / D_max"
    # The headline columns of a study's table, in this order, when the summary has them.
    nhead = split("eps_cv eps_peak rho_v nu_v rho_s nu_s eps_cs Lsat_over_Dmax band_width_over_Dmax null_div_max_ratio null_shear_max_ratio", HEAD, " ")
    SHORT["eps_cv"] = "ε_cv"; SHORT["eps_peak"] = "ε_peak"; SHORT["rho_v"] = "ρ_v"; SHORT["nu_v"] = "ν_v"
    SHORT["rho_s"] = "ρ_s"; SHORT["nu_s"] = "ν_s"; SHORT["eps_cs"] = "ε_cs"; SHORT["Lsat_over_Dmax"] = "L*_sat/D_max"
    SHORT["band_width_over_Dmax"] = "band/D_max"; SHORT["null_div_max_ratio"] = "null div"
    SHORT["null_shear_max_ratio"] = "null shear"
}
function fail(msg) { print "results-doc: " FILENAME ":" FNR ": " msg > "/dev/stderr"; bad = 1; exit 1 }
function meta(line) { sub(/^#[ ]*/, "", line); return line }
# A recorded setting ("# rattlers drop-triangles min_contacts 2"), not a sentence about the file.
function setting_line(line) { return line !~ /[:(]/ && split(line, w, " ") > 1 }

BEGIN { labels() }

# ---- summaries -----------------------------------------------------------------------
mode == "compare" && FNR == 1 { f++; fname[f] = FILENAME }
mode == "compare" && /^#/ {
    if ($0 !~ /^# key value err kind/ && setting_line($0)) { m = meta($0); fmeta[f] = fmeta[f] (fmeta[f] == "" ? "" : "; ") m }
    next
}
mode == "compare" && NF > 0 {
    if (NF != 4) fail("expected 'key value err kind', got " NF " fields")
    if (!($1 in seen)) { seen[$1] = 1; keys[++nk] = $1 }
    val[f, $1] = cell($2, $3, $4); kind[f, $1] = $4
    next
}
mode == "multi" && /^#/ { if ($0 !~ /^# setting key value err kind/ && setting_line($0)) mm = mm (mm == "" ? "" : "; ") meta($0); next }
mode == "multi" && NF > 0 {
    if (NF != 5) fail("expected 'setting key value err kind', got " NF " fields")
    if (!($1 in sseen)) { sseen[$1] = 1; sets[++ns] = $1 }
    if (!($2 in seen)) { seen[$2] = 1; keys[++nk] = $2 }
    val[$1, $2] = cell($3, $4, $5); has[$2] = 1
    next
}
mode == "captions" && FNR == NR { tpl[++nt] = $0; next }
mode == "captions" && /^#/ { next }
mode == "captions" && NF > 0 { if (NF != 4) fail("expected 'key value err kind'"); val[$1] = cell($2, $3, $4); next }

# ---- bench tables --------------------------------------------------------------------
function flushnotes() {
    if (nnotes) { print "```text"; for (i = 1; i <= nnotes; i++) print notes[i]; print "```"; print ""; nnotes = 0 }
}
function endtable() {
    if (intable) { print ""; intable = 0 }
    flushnotes()
}
function pending_to_notes() { if (havepend) { notes[++nnotes] = pend; havepend = 0 } }
function numlike(s) { sub(/%$/, "", s); return isnum(s) || s == "-" }
mode == "bench" && /^##/ { endtable(); pending_to_notes(); flushnotes(); t = $0; sub(/^##+[ ]*/, "", t); print "**" esc(t) "**"; print ""; next }
mode == "bench" && /^#[ ]*$/ { endtable(); pending_to_notes(); flushnotes(); next }
mode == "bench" && /^#/ {
    line = meta($0)
    if (intable && line ~ /:/) { tnotes[++ntn] = line; next }   # a note inside a table
    if (intable) { print ""; intable = 0; for (i = 1; i <= ntn; i++) notes[++nnotes] = tnotes[i]; ntn = 0 }
    pending_to_notes(); pend = line; havepend = 1
    next
}
mode == "bench" && NF == 0 {
    if (intable) { print ""; intable = 0; for (i = 1; i <= ntn; i++) notes[++nnotes] = tnotes[i]; ntn = 0 }
    pending_to_notes(); flushnotes(); next
}
mode == "bench" {
    if (!intable) {
        if (!havepend) fail("a data row without a header line")
        flushnotes()
        H = split(pend, hdr, " "); havepend = 0
        s = "|"; r = "|"; for (i = 1; i <= H; i++) { s = s " " esc(hdr[i]) " |"; r = r "---|" }
        print s; print r; intable = 1; ntn = 0
    }
    n = 0
    if (NF <= H) { for (i = 1; i <= NF; i++) c[++n] = $i }
    else {
        for (k = 0; k < NF && !numlike($(k + 1)); k++) ;
        if (k >= 1 && NF - k + 1 <= H) {
            c[++n] = $1; for (i = 2; i <= k; i++) c[n] = c[n] " " $i
            for (i = k + 1; i <= NF; i++) c[++n] = $i
        } else {
            for (i = 1; i < H; i++) c[++n] = $i
            c[++n] = $H; for (i = H + 1; i <= NF; i++) c[n] = c[n] " " $i
        }
    }
    while (n < H) c[++n] = ""
    s = "|"; for (i = 1; i <= H; i++) s = s " " esc(c[i]) " |"
    print s
    next
}

END {
    if (bad) exit 1
    if (mode == "bench") {
        if (intable) { print ""; for (i = 1; i <= ntn; i++) notes[++nnotes] = tnotes[i] }
        pending_to_notes(); flushnotes()
    }
    if (mode == "compare") {
        nref = 0
        if (ref != "") while ((getline line < ref) > 0) {
            if (line ~ /^#/ || line ~ /^[ ]*$/) continue
            split(line, w, " "); rk = w[1]; rv = w[2]; sub(/^[^ ]+[ ]+[^ ]+[ ]*/, "", line)
            refv[rk] = rv; refn[rk] = line; nref++
        }
        nn = split(names, nm, " ")
        s = "| quantity | the method |"; r = "|---|---|"
        for (i = 1; i <= f; i++) { s = s " " nm[i] " | kind |"; r = r "---|---|" }
        print s; print r
        for (j = 1; j <= nk; j++) {
            k = keys[j]
            s = "| " label(k) " | " ((k in refv) ? "≈ " refv[k] : "") " |"
            for (i = 1; i <= f; i++) s = s " " (((i, k) in val) ? esc(val[i, k]) " | " kind[i, k] : "— | ") " |"
            print s
        }
        print ""
        for (i = 1; i <= f; i++) if (fmeta[i] != "") print "- " nm[i] " (`" fname[i] "`): " esc(fmeta[i])
        first = 1
        for (k in refv) if (!(k in seen)) { if (first) { print ""; first = 0 }; print "- the method's " k " ≈ " refv[k] ": no key of that name in these summaries" }
        print ""
        if (nref) {
            print "The method's values, as the project's documents quote them (`scripts/results-doc.ref`):"
            print ""
            for (j = 1; j <= nk; j++) if (keys[j] in refv) print "- " label(keys[j]) " ≈ " refv[keys[j]] ": " refn[keys[j]]
            print ""
        }
    }
    if (mode == "multi") {
        if (mm != "") { print "Recorded with the summary: " esc(mm) "."; print "" }
        s = "| " setname " |"; r = "|---|"; nh = 0
        for (i = 1; i <= nhead; i++) if (HEAD[i] in has) { s = s " " SHORT[HEAD[i]] " |"; r = r "---|"; nh++ }
        if (nh) {
            print s; print r
            for (q = 1; q <= ns; q++) {
                s = "| " esc(sets[q]) " |"
                for (i = 1; i <= nhead; i++) if (HEAD[i] in has) s = s " " (((sets[q], HEAD[i]) in val) ? esc(val[sets[q], HEAD[i]]) : "—") " |"
                print s
            }
            print ""
        }
        print "Every key of the summary, one row each:"
        print ""
        s = "| key |"; r = "|---|"
        for (q = 1; q <= ns; q++) { s = s " " esc(sets[q]) " |"; r = r "---|" }
        print s; print r
        for (j = 1; j <= nk; j++) {
            s = "| " label(keys[j]) " |"
            for (q = 1; q <= ns; q++) s = s " " (((sets[q], keys[j]) in val) ? esc(val[sets[q], keys[j]]) : "—") " |"
            print s
        }
        print ""
    }
    if (mode == "captions") {
        for (t = 1; t <= nt; t++) {
            line = tpl[t]; out = ""
            while (match(line, /[{][A-Za-z0-9_.-]+[}]/)) {
                k = substr(line, RSTART + 1, RLENGTH - 2)
                if (!(k in val)) { print "results-doc: " FILENAME ": caption key '" k "' is not in the summary" > "/dev/stderr"; exit 1 }
                out = out substr(line, 1, RSTART - 1) val[k]
                line = substr(line, RSTART + RLENGTH)
            }
            print out line
        }
    }
}
