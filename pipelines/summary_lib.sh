# Shared by summary.sh and summary_observables.sh (sourced): how a tool's "# param value
# err" table becomes "key value err kind" rows. A fit's parameter is not always a value
# with an error (gran-collapse's metadata lines, docs/scaling.md): "# verdict rejected"
# makes every parameter of that fit "rejected" (value the optimum, err the fit's own, no
# bootstrap); "# bound NAME lower V" / "upper V" a two-sigma limit, written as
# "KEY V none lower-bound" / "upper-bound" (a two-sigma limit has no error); "# bound NAME none" or "# unconstrained NAME"
# (bounded on neither side) "KEY none none none"; "# birge B" (errors scaled by the Birge
# factor B = sqrt(chi2/dof)) appends "+birge" to the kind; gran-slope's "lsq" is a fit.
# SUMMARY_TOOL names the calling script in messages.
kind() { # kind FILE PARAM: the error kind of FILE ("# errors KIND ..."), or what replaces it
    awk -v p="$2" -v tool="${SUMMARY_TOOL:-summary}" '$1 == "#" && $2 == "errors" { k = $3 }
        $1 == "#" && $2 == "unconstrained" { for (i = 3; i <= NF; i++) if ($i == p) u = 1 }
        $1 == "#" && $2 == "verdict" && $3 == "rejected" { rej = 1 }
        $1 == "#" && $2 == "bound" && $3 == p { b = $4 }
        $1 == "#" && $2 == "birge" { birge = 1 }
        END { if (k == "") { print tool ": " FILENAME ": no \"# errors\" line" > "/dev/stderr"; exit 1 }
              if (k == "lsq") k = "fit"
              if (rej) print "rejected"
              else if (b == "lower" || b == "upper") print b "-bound"
              else if (b == "none" || u) print "none"
              else print k (birge ? "+birge" : "") }' "$1"
}
row() { # row KEY FILE PARAM: value, err and error kind of PARAM's line (the bound for a bound)
    local k
    k=$(kind "$2" "$3")
    awk -v k="$1" -v p="$3" -v kind="$k" '
        $1 == "#" && $2 == "bound" && $3 == p && ($4 == "lower" || $4 == "upper") { bound = $5 }
        !/^#/ && $1 == p { v = $2; e = $3; found = 1 }
        END { if (!found) exit 1
              if (kind == "none") printf "%s none none none\n", k
              else if (kind ~ /-bound$/) printf "%s %.6g none %s\n", k, bound, kind
              else printf "%s %.6g %.3g %s\n", k, v, e, kind }' "$2" ||
        { echo "${SUMMARY_TOOL:-summary}: $2: no '$3' row" >&2; exit 1; }
}
verdict_rows() { # verdict_rows PREFIX FILE: a collapse's goodness of fit, "PREFIX_chi2_dof Q 0 none"
    # and "PREFIX_chi2_level T 0 none" from its "# verdict V quality_per_dof Q level T" line
    # (rejected when Q > T); "none none none" for a table without a verdict.
    awk -v p="$1" '$1 == "#" && $2 == "verdict" { for (i = 3; i < NF; i++) { if ($i == "quality_per_dof") q = $(i + 1); if ($i == "level") t = $(i + 1) } }
        END { if (q == "" || t == "") printf "%s_chi2_dof none none none\n%s_chi2_level none none none\n", p, p
              else printf "%s_chi2_dof %.6g 0 none\n%s_chi2_level %.6g 0 none\n", p, q, p, t }' "$2"
}
