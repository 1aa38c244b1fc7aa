// gran-slope: the exponent of one curve as a power law over a range of scales.
#include <cmath>
#include <optional>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "io/table.hpp"
#include "scaling/slope.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-slope", "[OPTION]... [TABLE]",
        "Fit one curve of TABLE (gran-mean output, or a long table of them tagged with eps1; -\n"
        "or nothing for standard input) by a power law over a range of scales:\n"
        "ln y = ln A - rho ln L, weighted least squares with weights (y / y_err)^2, over every\n"
        "row with L-MIN <= L <= L-MAX except level 0 (the whole cell: its value is the cell's\n"
        "own strain over the window, not a scale of the field). rho_err: the least-squares\n"
        "error times sqrt(max(1, chi2/dof)); with --samples FILE --bootstrap N, the standard\n"
        "deviation of the refits of N ensembles drawn from the samples with replacement (each\n"
        "refit weighted by the data's errors, so a draw of identical samples still fits).\n"
        "This is the method's reading of rho at the critical stage: the slope over the whole\n"
        "range of L, where it says the power law spans every scale.");
    std::string input = "-", output, y, samples;
    std::optional<double> eps;
    gran::scaling::SlopeOptions o;
    tool.output_option(output);
    tool.option("y", y, "COLUMN", "the value column (default: the only column X with an X_err)");
    tool.option("eps", eps, "E", "the curve at eps1 = E (needed when TABLE holds several)");
    tool.option("l-min", o.range.l_min, "L", "leave out the rows with L below L", false);
    tool.option("l-max", o.range.l_max, "L", "leave out the rows with L above L", false);
    tool.flag("keep-whole-cell", o.range.keep_whole_cell, "fit the level-0 row (the whole cell) too");
    tool.option("samples", samples, "FILE", "per-sample table (gran-mean --per-sample) for the bootstrap");
    tool.option("bootstrap", o.bootstrap, "N", "bootstrap replicates over samples (with --samples)");
    tool.seed_option(o.seed);
    tool.positional("table", input);
    tool.epilog("Reads:  eps1 (optional) level L COLUMN COLUMN_err; --samples: sample eps1 level L COLUMN\n"
                "Writes: '# errors lsq|bootstrap', '# param value err' rows rho A L_min L_max npoints\n"
                "        chi2_dof (and rho_lsq, replicates with the bootstrap)");
    tool.example("gran-slope --y div --eps 0.0031 long.txt");
    tool.example("gran-slope --y div --eps 0.0031 --samples samples.txt --bootstrap 1000 long.txt");
    return tool.run(argc, argv, [&] {
        gran::cli::require(o.bootstrap >= 0, "--bootstrap must not be negative");
        if (o.bootstrap > 0 && samples.empty()) throw gran::UsageError("--bootstrap needs --samples FILE");
        if (!samples.empty() && o.bootstrap == 0) o.bootstrap = 1000;
        const auto table = gran::io::read_table(input);
        if (y.empty()) y = gran::scaling::default_value_column(table);
        std::optional<gran::io::Table> per_sample;
        if (!samples.empty()) per_sample = gran::io::read_table(samples);
        const auto result = gran::scaling::fit_slope(table, y, eps, per_sample ? &*per_sample : nullptr, o);
        gran::io::Output out(output);
        gran::scaling::write_slope(out.stream(), result);
        out.commit();
    });
}
