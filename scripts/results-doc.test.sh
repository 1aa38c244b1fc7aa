#!/usr/bin/env bash
# scripts/results-doc.test.sh: tests of scripts/results-doc.sh on planted results (a fake
# repository in a temporary folder): every kind rendered as its meaning (never value ± err
# for a bound, a rejected fit or an unconstrained parameter), unknown keys, settings,
# studies and bench files shown, the check failing on a stale document and on a
# hand-written result number in the README, and malformed summaries refused.
# usage: results-doc.test.sh   (exit 0 when every check passes; part of make docs-check)
set -euo pipefail
export LC_ALL=C
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
gen=$here/results-doc.sh
t=$(mktemp -d) && trap 'rm -rf "$t"' EXIT
fails=0
ok() { echo "ok: $1"; }
no() { echo "FAIL: $1" >&2; fails=$((fails + 1)); }
# has TEXT NAME: the generated document holds TEXT (a fixed string).
has() { if grep -qF -- "$1" "$t/out.md"; then ok "$2"; else no "$2 (no '$1')"; fi; }
hasnt() { if grep -qE -- "$1" "$t/out.md"; then no "$2 ('$1' found: $(grep -E -- "$1" "$t/out.md" | head -1))"; else ok "$2"; fi; }

r=$t/repo
mkdir -p "$r/figures/paper" "$r/figures/quick" "$r/figures/sweep-mu" "$r/figures/mine" "$r/bench/results" "$r/docs" "$r/scripts"
cp "$here"/results-doc.awk "$here"/results-doc.sh "$here"/results-doc.ref "$here"/results-doc.captions "$r/scripts/"
cat > "$r/figures/paper/summary.txt" <<'EOF'
# rattlers drop-triangles min_contacts 2
# key value err kind
eps_cv 0.00286506 1.52e-05 bootstrap
eps_peak 0.0062 0.00018 bootstrap
rho_v 0.33 113.4 rejected
nu_v 1.95 2 rejected
rho_s 0.3434 0.0103 bootstrap
nu_s 2.7 2 lower-bound
eps_cs 0.0045 0 upper-bound
Lsat_over_Dmax 18.2465 0.538 fit
band_width_over_Dmax none none scatter+bin
band_maps 3 5 count
band_resolution_over_Dmax 1.48885 0 none
null_div_max_ratio 1.65384 0.0865 bootstrap
null_div_max_ratio_L_over_Dmax 15.4832 0 bootstrap
null_div_onset_L_over_Dmax 0.966276 0.414 bootstrap
null_shear_max_ratio 1.33074 0.0187 bootstrap
null_shear_max_ratio_L_over_Dmax 3.71606 0 bootstrap
null_shear_onset_L_over_Dmax none none bootstrap
xi_over_Dmax 7.25 0.5 bootstrap+birge
rho_null 0.7 0.25 mystery-kind
EOF
cat > "$r/figures/quick/summary.txt" <<'EOF'
# key value err kind
eps_cv 0.0030 0.00006 bootstrap
eps_peak 0.0065 0.0005 bootstrap
rho_v 0.42 0.05 bootstrap
nu_v 2.0 0.2 bootstrap
rho_s 0.30 0.02 bootstrap
nu_s 5 1.43 unconstrained
eps_cs 0.0042 0.0001 bootstrap
Lsat_over_Dmax 6.9 1.2 fit
null_div_max_ratio 1.47 0.17 bootstrap
null_div_max_ratio_L_over_Dmax 4.9 0 bootstrap
null_div_onset_L_over_Dmax 0.64 0.18 bootstrap
null_shear_max_ratio 1.22 0.02 bootstrap
null_shear_max_ratio_L_over_Dmax 2.3 0 bootstrap
null_shear_onset_L_over_Dmax 0.63 0.17 bootstrap
EOF
cat > "$r/figures/sweep-mu/summary.txt" <<'EOF'
# one row per setting and summary key (pipelines/summary.sh: errors of the kind named)
# setting key value err kind
0.5 eps_cv 0.0025 0.00002 bootstrap
0.5 nu_s 3.1 1 lower-bound
0.5 band_crossover_over_Dmax 3.5 0.4 bootstrap
1 eps_cv 0.0029 0.00002 bootstrap
1 nu_s 4 0 upper-bound
EOF
cat > "$r/figures/mine/summary.txt" <<'EOF'
# key value err kind
eps_cv 0.004 0.0001 bootstrap
EOF
cat > "$r/bench/results/md.txt" <<'EOF'
# gran-biaxial, planted
# N threads beside steps wall_s particle_steps_per_s
10000 1 as-is 4000 1.6 2.5e+07
10000 2 as-is 4000 1.0 4.0e+07
40000 1 as-is 1000 1.7 2.0e+07
40000 2 as-is 1000 0.9 3.0e+07
# load average at the end: 1 1 1
EOF
cat > "$r/bench/results/newbench.txt" <<'EOF'
# a benchmark this generator has never seen
# case value message
alpha 1.5 ok
beta 2 failed with a long message | and a pipe
EOF
printf '# Planted\n\nSee `make -j2 figures`.\n\n<!-- begin generated: gallery (scripts/results-doc.sh) -->\n<!-- end generated: gallery -->\n' > "$r/README.md"

# 1. Rendering.
bash "$r/scripts/results-doc.sh" --root "$r" > "$t/out.md" 2> "$t/warn"
grep -q "headline 'engine, one thread, N = 202500 over N = 10000': no such row in bench/results/md.txt" "$t/warn" &&
    ok "a missing headline row is named on standard error" || no "a missing headline row is named on standard error: $(cat "$t/warn")"
# quiet: the planted md.txt lacks that row on purpose; any other message is shown
w() { "$@" 2> "$t/w" || { cat "$t/w" >&2; return 1; }; grep -v "no such row in bench/results/md.txt" "$t/w" >&2 || true; }
has "| 0.002865 ± 0.000015 |" "an error kind: value ± err, to the error's second significant digit"
has "| 18.25 ± 0.54 | fit |" "a fit error: value ± err, its kind beside it"
has "rejected (optimum 0.33)" "a rejected fit shows its optimum, without its error"
hasnt "113[.]4" "a rejected fit's error is not shown"
has "> 2.7 (2σ)" "a lower bound with its confidence"
has "| < 0.0045 |" "an upper bound without one (err 0)"
has "unconstrained (fit at 5)" "an unconstrained parameter says where the fit ended"
has "| 3 of 5 | count |" "a count as n of m"
has "| 1.489 | none |" "kind none: the value alone"
has "| 15.48 | bootstrap |" "an error of 0: the value alone"
has '`xi_over_Dmax`' "an unknown key is listed by its name"
has "7.25 ± 0.50" "a combined error kind (bootstrap+birge) is an error"
has "0.7 (mystery-kind: 0.25)" "an unknown kind is shown as it stands"
hasnt "0[.]33 ±|1[.]95 ±|2[.]7 ±|0[.]0045 ±|0[.]7 ±|5 ± 1[.]43|5[.]00 ±" "never value ± err for a bound, a rejected fit, an unconstrained parameter or an unknown kind"
has "| ρ_v (divergence collapse) | ≈ 0.55 |" "the method's value beside the study"
has "### Over mu" "a new sweep gets its section"
has '`band_crossover_over_Dmax`' "a key only one setting has is listed"
has "| > 3.1 (1σ) |" "a bound in a study's table"
has "| < 4 |" "an upper bound in a study's table"
has "### mine" "a study that is not shipped is listed under other studies"
has "| engine, N = 40000, two threads over one | 1.50 |" "a headline ratio computed from its rows"
has "### bench/results/newbench.txt" "an unknown bench file is rendered"
has "| beta | 2 | failed with a long message \\| and a pipe |" "a bench row's extra words go to its last column, a pipe escaped"
has "| engine, one thread, N = 202500 over N = 10000 | not measured |" "a missing headline row says so"
hasnt "$r" "no absolute path of the machine in the document"

# 2. The check: passes on a fresh write, fails on a stale document or README.
w bash "$r/scripts/results-doc.sh" --root "$r" --write
grep -q "ε_cv = 0.003000 ± 0.000060" "$r/README.md" && ok "the README's captions are filled from the quick summary" ||
    no "the README's captions are filled from the quick summary"
if bash "$r/scripts/results-doc.sh" --root "$r" --check 2> "$t/err"; then ok "check passes after --write"; else no "check passes after --write: $(cat "$t/err")"; fi
sed -i 's/^eps_cv 0.00286506/eps_cv 0.00296506/' "$r/figures/paper/summary.txt"
if bash "$r/scripts/results-doc.sh" --root "$r" --check 2> "$t/err"; then no "check fails when a summary changed"; else
    grep -q "docs/results.md differs" "$t/err" && ok "check fails when a summary changed" || no "check's message: $(cat "$t/err")"; fi
w bash "$r/scripts/results-doc.sh" --root "$r" --write
sed -i 's/^eps_cv 0.0030 /eps_cv 0.0031 /' "$r/figures/quick/summary.txt"
w bash "$r/scripts/results-doc.sh" --root "$r" > "$r/docs/results.md"  # the document made, the README not
if bash "$r/scripts/results-doc.sh" --root "$r" --check 2> "$t/err"; then no "check fails on stale README captions"; else
    grep -q "README.md's generated blocks differ" "$t/err" && ok "check fails on stale README captions" || no "check's message: $(cat "$t/err")"; fi
w bash "$r/scripts/results-doc.sh" --root "$r" --write

# 3. The README's hand-written numbers.
lint() { # LINE expect(pass|fail) NAME
    cp "$r/README.md" "$t/README.keep"
    printf '%s\n' "$1" >> "$r/README.md"
    if bash "$r/scripts/results-doc.sh" --root "$r" --check 2> "$t/err"; then got=pass; else got=fail; fi
    mv "$t/README.keep" "$r/README.md"
    [[ $got == "$2" ]] && ok "$3" || no "$3 (check: $got; $(cat "$t/err"))"
}
lint "The collapse gives ρ_v = 0.41 and ν_v = 1.69." fail "a decimal number in the README's prose is refused"
lint "The collapse gives ρ_v = 4 ± 1." fail "a ± in the README's prose is refused"
lint 'Run `gran-biaxial --until 0.007 --dt-factor 0.3`.' pass "numbers in inline code are inputs, allowed"
lint '<!-- measured 0.41 once -->' pass "numbers in an HTML comment are allowed"
lint "Five samples of 1 000 grains, see [the notes](docs/v1.2.md)." pass "integers and link targets are allowed"
printf '```sh\ngran-collapse long.txt --ec 0.008\n```\n' >> "$r/README.md"
bash "$r/scripts/results-doc.sh" --root "$r" --check 2> "$t/err" && ok "numbers in fenced code are allowed" || no "numbers in fenced code are allowed: $(cat "$t/err")"

# 4. Malformed input is refused with the file and line.
printf 'eps_cv 0.003 bootstrap\n' > "$r/figures/quick/summary.txt"
if bash "$r/scripts/results-doc.sh" --root "$r" > /dev/null 2> "$t/err"; then no "a 3-field summary row is refused"; else
    grep -q "figures/quick/summary.txt:1: expected 'key value err kind'" "$t/err" && ok "a 3-field summary row is refused with FILE:LINE" ||
        no "a 3-field summary row: message $(cat "$t/err")"; fi
printf '| | |\n{nu_v}\n' > "$r/scripts/results-doc.captions"
printf 'nu_s 2 1 lower-bound\n' > "$r/figures/quick/summary.txt"
if bash "$r/scripts/results-doc.sh" --root "$r" --write 2> "$t/err"; then no "a caption naming a key the summary lacks is refused"; else
    grep -q "caption key 'nu_v' is not in the summary" "$t/err" && ok "a caption naming a key the summary lacks is refused" || no "caption: $(cat "$t/err")"; fi

((fails == 0)) && echo "results-doc.test.sh: all passed" || { echo "results-doc.test.sh: $fails failed" >&2; exit 1; }
