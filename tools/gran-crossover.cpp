// gran-crossover: crossover length L* of each curve of a long table (broken power law).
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
        "scales (no crossover inside the data) is an error: leave it out with --max-eps or\n"
        "--exclude-eps.");
    std::string input = "-", output, y, exclude;
    double max_eps = 1e300;
    tool.output_option(output);
    tool.option("y", y, "COLUMN", "the value column (default: the only column X with an X_err)");
    tool.option("exclude-eps", exclude, "LIST", "leave out the curves at these eps1 (comma-separated)");
    tool.option("max-eps", max_eps, "E", "leave out the curves with eps1 > E", false);
    tool.positional("table", input);
    tool.epilog("Reads:  eps1 L COLUMN COLUMN_err (other columns ignored)\n"
                "Writes: eps1 Lstar Lstar_err rho rho_err, one row per eps1");
    tool.example("gran-crossover --y shear long.txt");
    return tool.run(argc, argv, [&] {
        const auto table = gran::io::read_table(input);
        if (y.empty()) y = gran::scaling::default_value_column(table);
        auto curves = gran::scaling::read_curves(table, y);
        std::vector<double> excluded;
        if (!exclude.empty()) excluded = gran::cli::parse_number_list("exclude-eps", exclude);
        gran::scaling::exclude_curves(curves, excluded, max_eps);
        if (curves.curves.empty()) throw gran::Failure("no curve left to fit");
        gran::scaling::require_positive_values(curves);
        std::vector<gran::scaling::Crossover> fits;
        for (const auto& c : curves.curves) fits.push_back(gran::scaling::fit_crossover(c));
        gran::io::Output out(output);
        {
            gran::io::TableWriter w(out.stream(), {"eps1", "Lstar", "Lstar_err", "rho", "rho_err"});
            for (const auto& f : fits) w.row({f.eps1, f.Lstar, f.Lstar_err, f.rho, f.rho_err});
            w.finish();
        }
        out.commit();
    });
}
