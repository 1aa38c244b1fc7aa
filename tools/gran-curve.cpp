// gran-curve: the ensemble mean of gran-biaxial curves, and eps_cv, eps_peak, tau_peak on it.
#include <optional>

#include "core/cli.hpp"
#include "io/output.hpp"
#include "io/table.hpp"
#include "scaling/response.hpp"

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-curve", "[OPTION]... CURVE...",
        "Average the gran-biaxial curve tables CURVE (one per sample) on a common eps1 grid\n"
        "(rows binned by round(eps1/BIN); the bins present in every curve are kept) and\n"
        "measure on the mean curve, after a running mean of half width --smooth: eps_cv, the\n"
        "eps1 of the maximum of epsv; eps_peak, the eps1 of the maximum of tau; epsv_max and\n"
        "tau_peak, those maxima. Errors, stated on the '# errors' line: with at least\n"
        "--min-bootstrap samples the standard deviation of the same estimates over --bootstrap\n"
        "resamplings of whole samples (bootstrap); with fewer, the standard error of the\n"
        "estimates on each sample's own curve (scatter); with one sample, 0 (none).\n"
        "A maximum in the last half width of the curves is an error (not passed yet).");
    std::vector<std::string> inputs;
    std::string output, mean_file;
    gran::scaling::PeakSettings settings;
    double bin = 0;
    long min_bootstrap = 5;
    tool.output_option(output);
    tool.output_file_option("mean", mean_file, "FILE", "write the mean curve 'eps1 epsv epsv_err tau tau_err n'");
    tool.option("bin", bin, "DE", "eps1 bin width [the median eps1 step of the first curve]", false);
    tool.option("smooth", settings.smooth, "H", "half width in eps1 of the running mean before the maxima");
    tool.option("bootstrap", settings.bootstrap, "N", "bootstrap replicates over samples");
    tool.option("min-bootstrap", min_bootstrap, "N", "fewest samples for the bootstrap");
    tool.seed_option(settings.seed);
    tool.positionals("curve", inputs, 1);
    tool.epilog("Reads:  eps1 epsv tau (other columns ignored)\n"
                "Writes: '# param value err' then rows eps_cv eps_peak epsv_max tau_peak nsamp (text)");
    tool.example("gran-curve --smooth 2e-3 --mean mean.txt run/s*/curve.txt");
    return tool.run(argc, argv, [&] {
        gran::cli::require_non_negative("bin", bin);
        gran::cli::require_non_negative("smooth", settings.smooth);
        gran::cli::require(settings.bootstrap >= 2, "--bootstrap must be at least 2");
        gran::cli::require(min_bootstrap >= 2, "--min-bootstrap must be at least 2");
        settings.min_bootstrap = static_cast<std::size_t>(min_bootstrap);
        std::vector<gran::scaling::ResponseCurve> curves;
        for (const auto& path : inputs) curves.push_back(gran::scaling::read_response(gran::io::read_table(path)));
        const auto ensemble = gran::scaling::bin_responses(curves, bin);
        const auto peaks = gran::scaling::measure_peaks(ensemble, settings);
        // Both outputs are complete before either is renamed into place.
        std::optional<gran::io::Output> m;
        if (!mean_file.empty()) {
            m.emplace(mean_file);
            gran::scaling::write_mean_response(m->stream(), gran::scaling::mean_response(ensemble));
        }
        gran::io::Output out(output);
        gran::scaling::write_peaks(out.stream(), peaks, settings);
        gran::io::commit_all({m ? &*m : nullptr, &out});
    });
}
