// gran-crossover: crossover length L* of each curve of a long table (broken power law).
#include <algorithm>
#include <optional>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "io/table.hpp"
#include "scaling/crossover.hpp"
#include "scaling/curves.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-crossover", "[OPTION]... [TABLE]",
        "Fit a broken power law to each curve of TABLE (a long table of gran-mean outputs\n"
        "tagged with eps1; - or nothing for standard input): ln y = ln A + rho max(ln L* - ln L, 0),\n"
        "a small-scale power law y ~ L^-rho meeting a plateau at L*, weighted by the\n"
        "standard errors. L*_err is half the width of the interval where chi2 rises by\n"
        "max(1, chi2/ndf) above its minimum. A curve whose best L* is at the end of its\n"
        "scales (no crossover inside the data) is an error (leave it out with --max-eps or\n"
        "--exclude-eps), or with --allow-none a row with found = 0. The saturation of L*\n"
        "along eps1: the first curve whose L* is within the combined error of the largest\n"
        "(or, past it, has none) and every later one are saturated (column saturated; at\n"
        "least --min-fit curves are kept unsaturated); --saturation FILE writes the\n"
        "saturation length Lsat (error-weighted mean L* of the saturated curves) and max_eps\n"
        "(midway between the last growing curve and the first saturated one).\n"
        "A second crossover length, the onset of the plateau: going up in L, where the curve\n"
        "first comes within a factor 1 + f (--onset-fraction, 0.1) of the fitted plateau (the\n"
        "first point inside and the one before it interpolated in ln L, ln y). Lonset_err: half the\n"
        "spread of the onsets of the curve moved up and down by its errors (the plateau the\n"
        "other way). On a smooth crossover the onset lies above the asymptotes' intersection\n"
        "L* (for y = L^-rho (1 + (L/L*)^2)^(rho/2), rho = 0.6, f = 0.1: 1.64 L*), on a sharp\n"
        "break below it (L* (1 + f)^(-1/rho)). --saturation also writes Lsat_onset.");
    std::string input = "-", output, y, exclude, saturation;
    double max_eps = 1e300, onset_fraction = gran::scaling::default_onset_fraction;
    bool allow_none = false;
    long min_fit = 3;
    tool.output_option(output);
    tool.option("y", y, "COLUMN", "the value column (default: the only column X with an X_err)");
    tool.option("exclude-eps", exclude, "LIST", "leave out the curves at these eps1 (comma-separated)");
    tool.option("max-eps", max_eps, "E", "leave out the curves with eps1 > E", false);
    tool.flag("allow-none", allow_none, "a curve without a crossover gets found = 0 instead of stopping");
    tool.output_file_option("saturation", saturation, "FILE", "write '# param value err' rows Lsat max_eps saturated_from nsaturated");
    tool.option("onset-fraction", onset_fraction, "F", "plateau onset: where the curve stays within (1 + F) x plateau",
                false);
    tool.option("min-fit", min_fit, "N", "curves always kept unsaturated");
    tool.positional("table", input);
    tool.epilog("Reads:  eps1 L COLUMN COLUMN_err (other columns ignored)\n"
                "Writes: eps1 Lstar Lstar_err rho rho_err found saturated Lonset Lonset_err onset_found\n"
                "        plateau plateau_err (the fitted y above L*),\n"
                "        one row per eps1 (found = 0: no crossover, Lstar and the rest 0;\n"
                "        onset_found = 0: the curve never comes within the band,\n"
                "        -1: it is inside from its first L on, Lonset = that L, an upper bound)");
    tool.example("gran-crossover --y shear --allow-none --saturation sat.txt long.txt");
    return tool.run(argc, argv, [&] {
        const auto table = gran::io::read_table(input);
        if (y.empty()) y = gran::scaling::default_value_column(table);
        auto curves = gran::scaling::read_curves(table, y);
        std::vector<double> excluded;
        if (!exclude.empty()) excluded = gran::cli::parse_number_list("exclude-eps", exclude);
        gran::scaling::exclude_curves(curves, excluded, max_eps);
        if (curves.curves.empty()) throw gran::Failure("no curve left to fit");
        gran::scaling::require_positive_values(curves);
        gran::cli::require(min_fit >= 0, "--min-fit must not be negative");
        gran::cli::require(onset_fraction > 0 && onset_fraction < 10, "--onset-fraction must be in (0, 10)");
        std::vector<gran::scaling::CrossoverRow> rows;
        for (const auto& c : curves.curves) {
            gran::scaling::CrossoverRow r;
            r.eps1 = c.eps1;
            if (allow_none) {
                auto f = gran::scaling::try_fit_crossover(c, nullptr, onset_fraction);
                if ((r.found = f.has_value())) r.fit = *f;
            } else {
                r.fit = gran::scaling::fit_crossover(c, onset_fraction);
                r.found = true;
            }
            rows.push_back(r);
        }
        const bool any = std::any_of(rows.begin(), rows.end(), [](const auto& r) { return r.found; });
        if (!any && !saturation.empty()) throw gran::Failure("no curve has a crossover: no saturation length");
        std::optional<gran::scaling::Saturation> sat;
        if (any) sat = gran::scaling::find_saturation(rows, static_cast<std::size_t>(min_fit));
        // Both outputs are complete before either is renamed into place.
        std::optional<gran::io::Output> s;
        if (!saturation.empty()) {
            s.emplace(saturation);
            gran::scaling::write_saturation(s->stream(), *sat);
        }
        gran::io::Output out(output);
        {
            gran::io::TableWriter w(out.stream(), {"eps1", "Lstar", "Lstar_err", "rho", "rho_err", "found", "saturated",
                                                   "Lonset", "Lonset_err", "onset_found", "plateau", "plateau_err"});
            for (const auto& r : rows) {
                const auto& f = r.fit;
                const double sat = r.saturated ? 1.0 : 0.0;
                const double onset = !f.onset_found ? 0.0 : f.onset_below ? -1.0 : 1.0;
                if (r.found)
                    w.row({r.eps1, f.Lstar, f.Lstar_err, f.rho, f.rho_err, 1.0, sat, f.Lonset, f.Lonset_err, onset,
                           f.plateau, f.plateau_err});
                else w.row({r.eps1, 0.0, 0.0, 0.0, 0.0, 0.0, sat, 0.0, 0.0, 0.0, 0.0, 0.0});
            }
            w.finish();
        }
        gran::io::commit_all({s ? &*s : nullptr, &out});
    });
}
