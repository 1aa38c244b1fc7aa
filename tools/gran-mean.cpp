// gran-mean: ensemble mean and standard error of scale tables, level by level.
#include <optional>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "io/table.hpp"
#include "scaling/ensemble.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-mean", "[OPTION]... TABLE...",
        "Average scale tables (gran-cg outputs, one per sample) level by level. Every\n"
        "column but level, W, L and ncells is a value column X; the output has, per level,\n"
        "the mean of W and L, the mean of each X and its standard error X_err (sample\n"
        "standard deviation with n - 1, divided by sqrt(n)), and the number of samples n.\n"
        "The tables must have the same columns and the same levels (otherwise exit 1,\n"
        "naming the first table that differs). A single table is reshaped with errors 0\n"
        "(it plots, but cannot weight a collapse fit). --tag adds constant columns, so that\n"
        "means at several strains can be joined with cat into the long table that\n"
        "gran-collapse and gran-crossover read.");
    std::vector<std::string> inputs, tag_texts;
    std::string output, per_sample, spread;
    long windows = 0;
    tool.output_option(output);
    tool.option("tag", tag_texts, "NAME=VALUE", "add a constant column NAME (for example eps1=0.01)");
    tool.output_file_option("per-sample", per_sample, "FILE",
                "also write the samples as one long table 'sample level W L X... TAG...' (sample = "
                "1, 2, ... in argument order), for gran-collapse --samples");
    tool.option("windows", windows, "K",
                "the tables are K successive windows per sample (sample 1's K windows, then sample 2's, ...): "
                "each sample's windows are averaged first, the errors are over samples", false);
    tool.output_file_option("window-spread", spread, "FILE",
                            "with --windows: write 'level W L X_wsd X_wrel X_wlag1 ... windows samples TAG...' "
                            "(the spread between successive windows) to FILE");
    tool.positionals("table", inputs, 1);
    tool.epilog("Reads:  level [W] L [ncells] X...\n"
                "Writes: level [W] L X X_err ... n TAG...\n"
                "--window-spread: X_wsd, the pooled within-sample standard deviation between a\n"
                "sample's windows, sqrt(mean over samples of their variance (K - 1)); X_wrel =\n"
                "X_wsd / mean X; X_wlag1, the correlation of successive windows about each sample's\n"
                "mean (near 0 for independent windows, near 1 for a slow drift).");
    tool.example("gran-mean --windows 4 --window-spread spread.txt --tag eps1=0.003 s1/w*.txt s2/w*.txt");
    tool.example("gran-mean --tag eps1=0.01 -o mean-0.01.txt sample*/cg-0.01.txt");
    return tool.run(argc, argv, [&] {
        std::vector<gran::scaling::Tag> tags;
        for (const auto& t : tag_texts) tags.push_back(gran::scaling::parse_tag(t));
        gran::cli::require(windows >= 0, "--windows must not be negative");
        if (!spread.empty() && windows == 0) throw gran::UsageError("--window-spread needs --windows K");
        std::vector<gran::io::Table> tables;
        for (const auto& path : inputs) tables.push_back(gran::io::read_table(path));
        std::optional<gran::scaling::WindowSpread> ws;
        if (windows) {
            ws = gran::scaling::window_spread(tables, static_cast<std::size_t>(windows));
            tables = ws->per_sample;
        }
        const auto mean = gran::scaling::ensemble_mean(tables);
        gran::io::Output out(output);
        gran::scaling::write_ensemble_mean(out.stream(), mean, tags);
        // Every output is complete before any is renamed into place.
        std::optional<gran::io::Output> samples_out, spread_out;
        if (!per_sample.empty()) {
            samples_out.emplace(per_sample);
            gran::scaling::write_per_sample(samples_out->stream(), tables, mean, tags);
        }
        if (ws && !spread.empty()) {
            spread_out.emplace(spread);
            gran::scaling::write_window_spread(spread_out->stream(), *ws, tags);
        }
        gran::io::commit_all({&out, samples_out ? &*samples_out : nullptr, spread_out ? &*spread_out : nullptr});
    });
}
