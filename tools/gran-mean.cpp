// gran-mean: ensemble mean and standard error of scale tables, level by level.
#include <optional>

#include "core/cli.hpp"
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
    std::string output, per_sample;
    tool.output_option(output);
    tool.option("tag", tag_texts, "NAME=VALUE", "add a constant column NAME (for example eps1=0.01)");
    tool.output_file_option("per-sample", per_sample, "FILE",
                "also write the samples as one long table 'sample level W L X... TAG...' (sample = "
                "1, 2, ... in argument order), for gran-collapse --samples");
    tool.positionals("table", inputs, 1);
    tool.epilog("Reads:  level [W] L [ncells] X...\n"
                "Writes: level [W] L X X_err ... n TAG...");
    tool.example("gran-mean --tag eps1=0.01 -o mean-0.01.txt sample*/cg-0.01.txt");
    return tool.run(argc, argv, [&] {
        std::vector<gran::scaling::Tag> tags;
        for (const auto& t : tag_texts) tags.push_back(gran::scaling::parse_tag(t));
        std::vector<gran::io::Table> tables;
        for (const auto& path : inputs) tables.push_back(gran::io::read_table(path));
        const auto mean = gran::scaling::ensemble_mean(tables);
        gran::io::Output out(output);
        gran::scaling::write_ensemble_mean(out.stream(), mean, tags);
        // Both outputs are complete before either is renamed into place.
        std::optional<gran::io::Output> samples;
        if (!per_sample.empty()) {
            samples.emplace(per_sample);
            gran::scaling::write_per_sample(samples->stream(), tables, mean, tags);
        }
        gran::io::commit_all({&out, samples ? &*samples : nullptr});
    });
}
