// gran-corr: spatial autocorrelation C(r) of the fluctuation field and its correlation length.
#include <optional>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "scaling/ensemble.hpp"
#include "strain/correlation.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-corr", "[OPTION]... TRIANGLES...",
        "Autocorrelation C(r) of the fluctuation field of each TRIANGLES table (gran-grad\n"
        "output, one per sample; - for standard input), averaged over the samples. The field\n"
        "(the gradient minus its area-weighted mean, as gran-cg --subtract-mean) is put on the\n"
        "periodic 2^K x 2^K map of gran-cg's cells (by centroid): S = sum of a f, A = sum of a per\n"
        "cell; C(d) = sum_c S_c S_c+d / sum_c A_c A_c+d over every lag d (by FFT), C(0) = 1, then\n"
        "averaged over the lags of minimum-image length r in bins of width BIN centred on\n"
        "0, BIN, 2 BIN, ... up to half the shorter side. div: the signed divergence; shear: the\n"
        "deviatoric pair (dudx - dvdy, dudy + dvdx), C = <s1 s1' + s2 s2'> / <s1^2 + s2^2>.\n"
        "The correlation length xi: where the mean C first falls to 1/e (linear interpolation\n"
        "between bins); its error the standard error of the samples' own xi. White noise gives\n"
        "xi of about 0.6 BIN (C falls from 1 to 0 within the first bin).");
    std::vector<std::string> inputs, tag_texts;
    std::string output, summary, field = "div";
    std::optional<std::uint64_t> level;
    std::optional<double> bin;
    double unit = 1;
    bool raw = false;
    int threads = 0;
    tool.output_option(output);
    tool.threads_option(threads);
    tool.option("field", field, "NAME", "div or shear");
    tool.option("level", level, "K", "map level (default: the deepest with 4^K <= 4 x triangles, at most 10)");
    tool.option("bin", bin, "DR", "bin width, in the length unit (default: the map cell's longer side)");
    tool.option("length-unit", unit, "D", "divide every length written by D (for example D_max)", false);
    tool.flag("raw", raw, "correlate the raw field (its mean not subtracted)");
    tool.option("tag", tag_texts, "NAME=VALUE", "add a constant column NAME (for example eps1=0.01)");
    tool.output_file_option("summary", summary, "FILE",
                            "write one row 'xi xi_err found bin cell level n n_xi TAG...' to FILE");
    tool.positionals("triangles", inputs, 1);
    tool.epilog("Reads:  cx cy area dudx dudy dvdx dvdy with '# cell', '# origin'\n"
                "Writes: r C C_err lags n TAG... ('# xi XI ERR', or '# xi lower-bound RMAX' when C stays\n"
                "        above 1/e; '# bin', '# cellsize', '# level'); C_err the standard error over\n"
                "        the samples. Summary found = 0: xi is r_max, a lower bound.");
    tool.example("gran-corr --length-unit 3 --tag eps1=0.0031 --summary xi.txt -o corr.txt s*/win/0.0031.tri");
    return tool.run(argc, argv, [&] {
        gran::cli::require_non_negative("threads", threads);
        gran::cli::require(unit > 0, "--length-unit must be positive");
        gran::cli::require(!bin || *bin > 0, "--bin must be positive");
        gran::cli::require(!level || *level <= 10, "--level must be between 0 and 10");
        gran::strain::CorrelationOptions o;
        o.field = gran::strain::parse_corr_field(field);
        if (level) o.level = static_cast<int>(*level);
        o.bin = bin;
        o.subtract_mean = !raw;
        o.length_unit = unit;
        std::vector<gran::strain::CorrTag> tags;
        for (const auto& t : tag_texts) {
            const auto tag = gran::scaling::parse_tag(t);
            tags.emplace_back(tag.name, tag.value);
        }
        std::vector<gran::strain::TriangleField> samples;
        for (const auto& path : inputs) samples.push_back(gran::strain::read_triangles(path, threads));
        const auto e = gran::strain::ensemble_correlation(samples, o);
        gran::io::Output out(output);
        gran::strain::write_correlation(out.stream(), e, tags);
        std::optional<gran::io::Output> sum;
        if (!summary.empty()) {
            sum.emplace(summary);
            gran::strain::write_correlation_summary(sum->stream(), e, tags);
        }
        gran::io::commit_all({&out, sum ? &*sum : nullptr}); // both complete before either is in place
    });
}
