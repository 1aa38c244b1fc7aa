# gran-mean's output for a single sample (gran-mean needs two tables or more):
# each value column X followed by X_err = 0, then n = 1 and the TAG column.
# usage: awk -v tag=NAME=VALUE -f one_mean.awk CG_TABLE
BEGIN { split(tag, t, "="); tname = t[1]; tval = t[2] }
/^#/ { if (hdr != "") print hdr; hdr = $0; next }
NF == 0 { next }
{
    if (!ncol) {
        n = split(substr(hdr, 2), h, " ")
        line = "#"
        for (i = 1; i <= n; i++) {
            if (h[i] == "ncells") continue
            line = line " " h[i]
            if (h[i] != "level" && h[i] != "W" && h[i] != "L") line = line " " h[i] "_err"
        }
        print line " n " tname
        ncol = n
    }
    line = ""
    for (i = 1; i <= n; i++) {
        if (h[i] == "ncells") continue
        line = line (line == "" ? "" : " ") $i
        if (h[i] != "level" && h[i] != "W" && h[i] != "L") line = line " 0"
    }
    print line " 1 " tval
}
