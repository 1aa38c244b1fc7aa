// gran-collapse: exponents rho, nu (and ec) of the data collapse of curves at several eps1.
#include <algorithm>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/cli.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "io/table.hpp"
#include "scaling/bayes.hpp"
#include "scaling/bootstrap.hpp"
#include "scaling/collapse.hpp"

namespace {
const char* const about =
    "Find the exponents of the collapse <X>(L, eps1) = L^-rho H(L Delta^nu), Delta = (ec - eps1)/ec,\n"
    "of the curves in LONGTABLE (gran-mean outputs tagged with eps1, joined with cat;\n"
    "- or nothing for standard input). The raw means are fitted (the form holds for them);\n"
    "--normalize mesh divides each curve by its own mesh-scale value (the row with W = 0,\n"
    "else the smallest L) first. The quality S is Houdayer-Hartmann's on ln x = ln(L Delta^nu),\n"
    "ln y = ln(<X> L^rho), made continuous: each point against the other curves' cubic\n"
    "interpolants, whose weights go smoothly to 0 at the ends of each curve (no notches);\n"
    "minimum-overlap safeguard; S is minimised over a grid, then locally (NLopt Subplex).\n"
    "Verdict: chi2 = N S / 2 over dof = N / 2 - parameters; '# verdict rejected' when\n"
    "chi2/dof > 1 + 3 sqrt(2/dof) (no bootstrap then). Errors: with --bootstrap N --samples\n"
    "FILE, the standard deviation of N full refits of resampled samples times B; otherwise\n"
    "the covariance 4 B^2 H^-1, H the Hessian of N S at the minimum (or the profile of N S\n"
    "where it is not positive definite, and always with --fit-ec); B = sqrt(max(1, chi2/dof))\n"
    "is the Birge factor ('# birge' line when above 1). --method bayes instead maximises\n"
    "the likelihood of a Gaussian-process master curve (Harada 2011) and reports the\n"
    "posterior's standard deviations (Laplace approximation). A parameter the data bound on\n"
    "one side only is a two-sigma limit on a '# bound NAME lower|upper VALUE' line; one\n"
    "bound on neither side is '# bound NAME none' and named on '# unconstrained', with the\n"
    "error of a value anywhere in the search box (exit 1 for either with --strict).";
} // namespace

int main(int argc, char** argv)
{
    gran::cli::Tool tool("gran-collapse", "[OPTION]... [LONGTABLE]", about);
    std::string input = "-", output, y, exclude, normalize = "none", collapsed, samples, local_fit = "cubic", method = "hh", profile;
    std::optional<double> ec;
    bool fit_ec = false, strict = false;
    double ec_min = 0, ec_max = 0, max_eps = 1e300, l_min = 0;
    gran::scaling::CollapseOptions options;
    gran::scaling::FitSettings settings;
    int bootstrap = 0, grid = 41;
    std::uint64_t seed = 1;
    tool.option("y", y, "COLUMN", "the value column (default: the only column X with an X_err)");
    tool.option("ec", ec, "EPS", "the critical strain, fixed");
    tool.flag("fit-ec", fit_ec, "fit ec too (searched above the largest eps1 in the fit)");
    tool.option("ec-min", ec_min, "A", "lower bound of ec with --fit-ec [largest eps1]", false);
    tool.option("ec-max", ec_max, "B", "upper bound of ec with --fit-ec [2 x largest eps1]", false);
    tool.option("min-delta", options.min_delta, "D", "leave out curves with Delta < D");
    tool.option("x-min", options.x_min, "X", "leave out points with L Delta^nu < X", false);
    tool.option("l-min", l_min, "LMIN", "leave out points with L < LMIN (after the normalisation by the mesh value)", false);
    tool.option("x-max", options.x_max, "X", "leave out points with L Delta^nu > X", false);
    tool.option("exclude-eps", exclude, "LIST", "leave out the curves at these eps1 (comma-separated)");
    tool.option("max-eps", max_eps, "E", "leave out the curves with eps1 > E (saturated)", false);
    tool.option("normalize", normalize, "HOW", "none (fit the raw means) or mesh (divide by the mesh-scale value)");
    tool.option("min-overlap", options.min_overlap, "F", "fraction of the points that must be compared");
    tool.option("method", method, "M", "hh (Houdayer-Hartmann quality) or bayes (Gaussian-process likelihood)");
    tool.option("local-fit", local_fit, "HOW",
                "each curve's interpolant: cubic (exact for parabolas; 'quadratic' is the same) or line");
    tool.option("rho-min", settings.rho_min, "R", "search box of rho");
    tool.option("rho-max", settings.rho_max, "R", "search box of rho");
    tool.option("nu-min", settings.nu_min, "V", "search box of nu");
    tool.option("nu-max", settings.nu_max, "V", "search box of nu");
    tool.option("grid", grid, "N", "grid points per exponent (ec: N/2 or more)");
    tool.output_option(output);
    tool.output_file_option("collapsed", collapsed, "FILE", "write the collapsed points 'eps1 delta x y yerr used'");
    tool.output_file_option("profile", profile, "FILE",
                            "write the profile of S over each parameter (the others minimised), one block each");
    tool.option("bootstrap", bootstrap, "N", "bootstrap replicates over samples (needs --samples)");
    tool.input_file_option("samples", samples, "FILE", "per-sample long table (gran-mean --per-sample, joined with cat)");
    tool.flag("strict", strict, "exit 1 when an exponent is not determined by the data");
    tool.seed_option(seed);
    tool.threads_option(settings.threads);
    tool.positional("longtable", input);
    tool.epilog("Reads:  eps1 L COLUMN COLUMN_err [W] [level]\n"
                "Writes: '# param value err' then rows rho nu ec quality npoints ncurves dof quality_per_dof (text)");
    tool.example("cat mean-*.txt | gran-collapse --y shear --fit-ec --max-eps 0.03 --collapsed c.txt");
    namespace sc = gran::scaling;
    return tool.run(argc, argv, [&] {
        gran::cli::require(ec.has_value() != fit_ec, "give exactly one of --ec EPS and --fit-ec");
        gran::cli::require(normalize == "mesh" || normalize == "none", "--normalize must be 'mesh' or 'none'");
        gran::cli::require(local_fit == "line" || local_fit == "cubic" || local_fit == "quadratic",
                           "--local-fit must be 'cubic' or 'line'");
        if (local_fit == "quadratic") local_fit = "cubic";
        options.interpolant = local_fit == "line" ? sc::Interpolant::line : sc::Interpolant::cubic;
        gran::cli::require(method == "hh" || method == "bayes", "--method must be 'hh' or 'bayes'");
        gran::cli::require(method == "hh" || bootstrap == 0, "--method bayes gives posterior errors: no --bootstrap");
        gran::cli::require((bootstrap > 0) == !samples.empty(), "--bootstrap N and --samples FILE go together");
        gran::cli::require(bootstrap >= 0, "--bootstrap must not be negative");
        gran::cli::require(grid >= 3, "--grid must be at least 3");
        gran::cli::require(options.x_max > options.x_min, "--x-max must be above --x-min");
        gran::cli::require(settings.rho_max > settings.rho_min && settings.nu_max > settings.nu_min,
                           "empty search box for rho or nu");
        gran::cli::require(!fit_ec || ec_max == 0 || ec_max > ec_min, "--ec-max must be above --ec-min");
        gran::cli::require(fit_ec || (ec_min == 0 && ec_max == 0), "--ec-min and --ec-max go with --fit-ec");
        gran::cli::require_non_negative("x-min", options.x_min);
        gran::cli::require_non_negative("l-min", l_min);
        gran::cli::require(options.min_overlap > 0 && options.min_overlap <= 1, "--min-overlap must be in (0, 1]");
        gran::cli::require_non_negative("min-delta", options.min_delta);
        settings.grid_rho = settings.grid_nu = grid;
        settings.grid_ec = std::max(grid / 2, 3);
        settings.fit_ec = fit_ec;
        settings.ec = ec.value_or(0);
        settings.ec_min = ec_min;
        settings.ec_max = ec_max;
        sc::Preparation how;
        how.normalize = normalize == "mesh";
        if (!exclude.empty()) how.exclude = gran::cli::parse_number_list("exclude-eps", exclude);
        how.max_eps = max_eps;
        how.l_min = l_min;

        const auto table = gran::io::read_table(input);
        if (y.empty()) y = sc::default_value_column(table);
        const sc::CurveSet raw = sc::read_curves(table, y);
        sc::Prepared prep = sc::prepare_curves(raw, how);
        sc::CollapseProblem problem(prep.fit, options);
        sc::resolve_ec_range(problem, settings);
        sc::FitResult fit = method == "bayes" ? sc::bayes_fit_result(problem, prep.fit, settings)
                                              : sc::fit_collapse(problem, settings);
        std::vector<std::pair<std::string, std::string>> meta{{"y", y}, {"normalize", normalize}};
        if (method == "bayes") meta.emplace_back("method", "bayes");
        if (options.interpolant == sc::Interpolant::line) meta.emplace_back("local-fit", local_fit);
        if (method == "bayes") sc::judge_fit(fit, fit_ec ? 3 : 2);
        // The verdict first: a rejected collapse gets no bootstrap (its spread would be that of
        // minima of a quality that does not describe the data).
        meta.emplace_back("verdict", std::string(fit.dof > 0 ? fit.rejected ? "rejected" : "accepted" : "none") + " quality_per_dof " +
                                         gran::cli::format_number(fit.quality_per_dof) + " level " +
                                         gran::cli::format_number(fit.reject_level));
        std::optional<sc::SampleTable> st;
        if (bootstrap > 0 && !fit.rejected) {
            st = sc::read_samples(gran::io::read_table(samples), y);
            sc::check_samples_match(*st, raw);
        }
        sc::collapse_errors(fit, meta, st ? &*st : nullptr, how, options, settings, bootstrap, seed, method == "bayes");
        const bool intervals = method != "bayes" && (bootstrap == 0 || fit.rejected) && !fit.hessian;
        const std::string bounded = sc::append_determination(meta, fit, fit_ec, intervals, method != "bayes");
        if (strict && (!fit.unconstrained.empty() || !bounded.empty()))
            throw gran::Failure("not determined by the data: " + fit.unconstrained + (fit.unconstrained.empty() || bounded.empty() ? "" : " ") +
                                bounded + " (the collapse quality does not rise by two sigma before the edge of the search box)");
        // The profiles are computed before any output is written; all outputs are complete
        // before any is renamed into place.
        std::ostringstream profiles;
        if (!profile.empty()) sc::write_profiles(profiles, problem, settings, fit);
        gran::io::Output out(output);
        sc::write_collapse_report(out.stream(), fit, fit_ec, meta);
        std::optional<gran::io::Output> c, pr;
        if (!collapsed.empty()) {
            c.emplace(collapsed);
            sc::write_collapsed(c->stream(), sc::collapsed_points(prep.fit, prep.excluded, fit.p, options));
        }
        if (!profile.empty()) {
            pr.emplace(profile);
            pr->stream() << profiles.str();
        }
        gran::io::commit_all({&out, c ? &*c : nullptr, pr ? &*pr : nullptr}); // all complete before any is in place
    });
}
