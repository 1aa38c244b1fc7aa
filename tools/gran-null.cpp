// gran-null: the null test as a number, measured / reshuffled per level with a
// bootstrap error over samples.
#include <optional>

#include "core/cli.hpp"
#include "io/output.hpp"
#include "io/table.hpp"
#include "scaling/null.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-null", "[OPTION]... MEASURED... --null RESHUFFLED...",
        "Compare the scale tables of several samples (MEASURED, gran-cg outputs) with their\n"
        "reshuffled counterparts (RESHUFFLED, gran-cg --shuffle on the same triangles, given\n"
        "with --null in the same sample order). Per level and field: the ratio\n"
        "R = sum over samples of the measured mean / sum of the reshuffled mean, and its\n"
        "error, the standard deviation of R over --bootstrap replicates that draw the samples\n"
        "with replacement. R = 1 within errors: the field is uncorrelated at that scale.\n"
        "--summary writes, per field, the largest R over the coarse-grained levels and the\n"
        "onset of correlations (the smallest L where R > 1 + 2 err).");
    std::vector<std::string> measured, reshuffled, tag_texts;
    std::string output, summary;
    int replicates = 1000;
    double unit = 1;
    std::uint64_t seed = 1;
    tool.output_option(output);
    tool.seed_option(seed);
    tool.option("null", reshuffled, "FILE", "a reshuffled table (once per sample, in the order of MEASURED)");
    tool.option("bootstrap", replicates, "B", "bootstrap replicates");
    tool.option("tag", tag_texts, "NAME=VALUE", "add a constant column NAME (for example eps1=0.003)");
    tool.output_file_option("summary", summary, "FILE", "write 'key value err' lines per field to FILE");
    tool.option("length-unit", unit, "D", "lengths in --summary in units of D (for example D_max)", false);
    tool.positionals("measured", measured, 1);
    tool.epilog("Reads:  level [W] L [ncells] FIELD...   (both kinds of table)\n"
                "Writes: level [W] L FIELD_ratio FIELD_ratio_err ... n TAG...   (# bootstrap B)\n"
                "Summary keys: FIELD_max_ratio R err, FIELD_max_ratio_L L 0, FIELD_onset_L L dL\n"
                "(dL: the distance to the level below; 'none none' when R never exceeds 1 + 2 err).\n"
                "One sample: errors 0 and no onset. --length-unit 1 by default.");
    tool.example("gran-null s*/cg.txt --null s1/null.txt --null s2/null.txt --null s3/null.txt -o ratio.txt");
    return tool.run(argc, argv, [&] {
        gran::cli::require(replicates >= 10, "--bootstrap must be at least 10");
        gran::cli::require_positive("length-unit", unit);
        std::vector<gran::scaling::Tag> tags;
        for (const auto& t : tag_texts) tags.push_back(gran::scaling::parse_tag(t));
        std::vector<gran::io::Table> a, b;
        for (const auto& p : measured) a.push_back(gran::io::read_table(p));
        for (const auto& p : reshuffled) b.push_back(gran::io::read_table(p));
        const auto r = gran::scaling::null_ratio(a, b, replicates, seed);
        gran::io::Output out(output);
        gran::scaling::write_null_ratio(out.stream(), r, tags);
        // Both outputs are complete before either is renamed into place.
        std::optional<gran::io::Output> s;
        if (!summary.empty()) {
            s.emplace(summary);
            gran::scaling::write_null_summary(s->stream(), r, unit);
        }
        gran::io::commit_all({&out, s ? &*s : nullptr});
    });
}
