#include "dem/biaxial.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <omp.h>

#include "core/error.hpp"
#include "core/paths.hpp"
#include "dem/prepare.hpp"
#include "io/input.hpp"
#include "io/numbers.hpp"
#include "io/output.hpp"
#include "io/table.hpp"

namespace gran::dem {

const std::vector<std::string> curve_columns = {"step", "time",  "eps1",  "eps2",    "epsv", "sigma1",
                                                "sigma2", "tau", "coord", "sliding", "ke"};

double strain_rate_from_inertial(double inertial, double sigma3, double mean_diameter)
{
    return inertial * std::sqrt(sigma3) / mean_diameter;
}

namespace {

/// Limits of a sane run (issue 16): a curve longer than this is a mistyped interval,
/// a run longer than this many steps would not end in a lifetime at any engine speed.
constexpr double max_curve_rows = 1e8, max_checkpoints = 1e6, max_steps = 1e10;

/// A count for a message, to three digits ("1e+27").
std::string rough(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

double mean_diameter(const System& s)
{
    double d = 0;
    for (const Grain& g : s.grains()) d += 2 * g.a;
    return s.size() ? d / static_cast<double>(s.size()) : 1.0;
}

double min_radius(const System& s)
{
    double r = INFINITY;
    for (const Grain& g : s.grains()) r = std::min(r, g.a);
    return r;
}

double total_mass(const System& s)
{
    double m = 0;
    for (const Grain& g : s.grains()) m += 1.0 / g.inv_m;
    return m;
}

/// First multiple k * step of 'every' strictly above eps (consistent with the >= test below).
/// run() bounds eps / every up front, so k stays far inside the 64-bit range.
std::int64_t next_multiple(double eps, double every)
{
    const double q = std::floor(eps / every);
    if (!(std::abs(q) < 4e18)) throw Failure("interval " + io::to_text(every) + " is too small for eps1 " + io::to_text(eps));
    auto k = static_cast<std::int64_t>(q);
    while (static_cast<double>(k) * every <= eps) ++k;
    while (k > 0 && static_cast<double>(k - 1) * every > eps) --k;
    return k;
}

struct IndexRow {
    std::string file;
    double eps1;
    std::int64_t step;
    std::string rest; // target and role for snapshots; empty for checkpoints
};

/// Rows of an existing index.txt (file eps1 step ...); missing file = no rows.
std::vector<IndexRow> read_index(const std::string& path)
{
    std::vector<IndexRow> rows;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream w(line);
        IndexRow r;
        std::string e, st;
        if (!(w >> r.file >> e >> st)) continue;
        double eps;
        std::int64_t step;
        if (!io::parse_double(e, eps) || !io::parse_int(st, step)) continue;
        r.eps1 = eps;
        r.step = step;
        std::string t;
        while (w >> t) r.rest += (r.rest.empty() ? "" : " ") + t;
        rows.push_back(r);
    }
    return rows;
}

void write_index(const std::string& path, std::vector<IndexRow> rows, const std::string& header)
{
    std::stable_sort(rows.begin(), rows.end(), [](const IndexRow& u, const IndexRow& v) { return u.step < v.step; });
    io::write_atomically(path, [&](std::ostream& os) {
        os << header << "\n";
        for (const auto& r : rows) {
            os << r.file << " " << io::to_text(r.eps1) << " " << r.step;
            if (!r.rest.empty()) os << " " << r.rest;
            os << "\n";
        }
    });
}

/// A duration for the progress line: "42 s", "12 min 5 s", "3 h 20 min".
std::string duration_text(double seconds)
{
    const long s = std::lround(std::max(0.0, seconds));
    if (s < 60) return std::to_string(s) + " s";
    if (s < 3600) return std::to_string(s / 60) + " min " + std::to_string(s % 60) + " s";
    return std::to_string(s / 3600) + " h " + std::to_string(s % 3600 / 60) + " min";
}

std::string join(const std::string& dir, const std::string& file)
{
    if (dir.empty()) return file;
    return dir.back() == '/' ? dir + file : dir + "/" + file;
}

void make_dir(const std::string& dir)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Failure(dir + ": cannot create directory: " + ec.message());
}

/// c with its grains in id order. The engine's sums run in array order, and a chaotic
/// packing amplifies their last bits: the same packing with its rows in another order
/// (LAMMPS writes them in processor order) ended at tau 1.890 instead of 1.929 at
/// eps1 = 0.006. Sorted, the run depends on the packing only; an input already in id
/// order (every gran-prepare output) is used as it is, so its run is unchanged.
io::Configuration sorted_by_id(const io::Configuration& c)
{
    const std::size_t n = c.size();
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.id[a] < c.id[b]; });
    io::Configuration s = c;
    auto permute = [&](auto& dst, const auto& src) {
        if (src.size() != n) return; // an absent optional column (velocities)
        for (std::size_t i = 0; i < n; ++i) dst[i] = src[order[i]];
    };
    permute(s.id, c.id);
    permute(s.type, c.type);
    permute(s.x, c.x);
    permute(s.y, c.y);
    permute(s.radius, c.radius);
    permute(s.ix, c.ix);
    permute(s.iy, c.iy);
    permute(s.vx, c.vx);
    permute(s.vy, c.vy);
    permute(s.omega, c.omega);
    return s;
}

} // namespace

void check_outputs(const BiaxialOutputs& out, const std::string& input, const std::string& resume)
{
    for (std::size_t k = 0; k < out.snap_values.size(); ++k) {
        // The target's text names its files and is stored in checkpoints (at most 64 characters:
        // a longer one was refused at the first checkpoint, after the work).
        if (out.snap_text[k].size() > 64)
            throw UsageError("--snap-at target '" + out.snap_text[k] + "' is longer than 64 characters");
        // The b snapshot comes at eps1(a) + W: a target the run cannot complete is an error now,
        // not a pair silently missing after the run (the slack: a sum of two decimals).
        if (!(out.snap_values[k] + out.window <= out.until + 1e-12))
            throw UsageError("--snap-at " + out.snap_text[k] + " and --window " + io::to_text(out.window) +
                             " need --until at least " + io::to_text(out.snap_values[k] + out.window) + " (got " +
                             io::to_text(out.until) + ")");
    }
    // The files the folders will hold may name no input and no other output.
    auto in_folder = [](const std::string& dir, const std::string& name) {
        return dir.empty() || dir.back() == '/' ? dir + name : dir + "/" + name;
    };
    std::vector<NamedPath> reads{{"", input}, {"--resume", resume, "--checkpoint"}},
        writes{{"--curve", out.curve_path}, {"--checkpoint", out.checkpoint_path}};
    if (!out.snap_text.empty()) {
        writes.push_back({"--snap-dir", in_folder(out.snap_dir, "index.txt")});
        for (const auto& t : out.snap_text)
            for (const char* role : {"_a.gran", "_b.gran"})
                writes.push_back({"--snap-at " + t, in_folder(out.snap_dir, t + role)});
        if (!out.keep_dir.empty() && same_file(out.keep_dir, out.snap_dir))
            throw UsageError("--keep-checkpoints and --snap-dir name the same folder '" + out.keep_dir +
                             "' (both write index.txt there)");
    }
    if (!out.keep_dir.empty()) writes.push_back({"--keep-checkpoints", in_folder(out.keep_dir, "index.txt")});
    check_distinct_files(reads, writes);
}

void BiaxialRun::start(const io::Configuration& input, const BiaxialPhysics& ph)
{
    const bool in_id_order = std::is_sorted(input.id.begin(), input.id.end());
    const io::Configuration sorted = in_id_order ? io::Configuration{} : sorted_by_id(input);
    const io::Configuration& c = in_id_order ? input : sorted;
    Params p;
    p.mu = ph.mu.value_or(1.0);
    p.zeta = ph.zeta.value_or(p.zeta);
    p.k_n = ph.k_n.value_or(1000.0) * ph.sigma3.value_or(1.0);
    p.kt_ratio = ph.kt_ratio.value_or(1.0);
    p.integrator = ph.integrator.value_or(Integrator::gear);
    if (ph.skin) p.skin = *ph.skin;
    st = BiaxialState{};
    st.inertial = ph.inertial.value_or(5e-5);
    st.sigma3 = ph.sigma3.value_or(1.0);
    if (c.size() == 0) throw InputError("", 0, "the configuration holds no grains");
    // The step counter starts at the configuration's timestep and must stay exact as a double.
    if (c.timestep < 0 || c.timestep > (std::int64_t{1} << 52))
        throw InputError("", 0, "timestep " + std::to_string(c.timestep) + " is out of range for a run (0 to 2^52)");
    double rmin = INFINITY, dsum = 0;
    for (double r : c.radius) {
        rmin = std::min(rmin, r);
        dsum += 2 * r;
    }
    st.strain_rate = strain_rate_from_inertial(st.inertial, st.sigma3, dsum / static_cast<double>(c.size()));
    if (ph.strain_per_step) p.dt = *ph.strain_per_step / st.strain_rate;
    else p.dt = time_step_from_factor(ph.dt_factor.value_or(default_dt_factor(p.integrator)), rmin, p.k_n);
    if (ph.gamma_n && ph.damping.value_or(Damping::per_pair) != Damping::rate)
        throw UsageError("--gamma-n needs --damping-mode rate");
    if (ph.gamma_n && !(std::isfinite(*ph.gamma_n) && *ph.gamma_n >= 0))
        throw UsageError("--gamma-n must not be negative (got " + io::to_text(*ph.gamma_n) + ")");
    sys = System{};
    sys.set_params(p);
    sys.load(c);
    if (ph.damping.value_or(Damping::per_pair) == Damping::rate) {
        // One rate for the whole run; by default the per-pair law's mean rate over the contacts
        // of the loaded configuration (the load evaluated them), so the mean damping is unchanged.
        double g = ph.gamma_n ? *ph.gamma_n : sys.mean_pair_damping_rate();
        if (!std::isfinite(g))
            throw Failure("--damping-mode rate: the configuration has no contacts to take the mean damping rate "
                          "over; give --gamma-n");
        Params q = sys.params();
        q.damping = Damping::rate;
        q.gamma_n = g;
        sys.set_params(q);
    }
    CellAxis& y = sys.cy;
    y.mode = CellAxis::Mode::strain_rate;
    y.L_ref = sys.reference.ly();
    y.e0 = 1.0 - y.L / y.L_ref;
    y.step0 = sys.step;
    y.de = st.strain_rate * p.dt;
    y.L1 = -y.L_ref * y.de / p.dt;
    CellAxis& x = sys.cx;
    x.mode = CellAxis::Mode::stress_mass;
    x.target = st.sigma3;
    x.mass = ph.cell_mass.value_or(total_mass(sys) / std::sqrt(static_cast<double>(sys.size())));
    x.L1 = 0;
    if (!(x.mass > 0)) throw UsageError("--cell-mass must be positive");
    sys.initial_forces();
    m_resumed = false;
    m_curve.clear();
}

void BiaxialRun::resume(const std::string& path, const BiaxialPhysics& ph)
{
    std::string data = io::read_all(path);
    decode_checkpoint(data, path, sys, st);
    m_resumed = true;
    m_curve.clear();
    auto conflict = [&](const char* option, bool differs) {
        if (differs)
            throw UsageError(std::string("--") + option + " differs from the checkpoint " + display_name(path) +
                             " (physics options come from the checkpoint)");
    };
    const Params& p = sys.params();
    conflict("mu", ph.mu && *ph.mu != p.mu);
    conflict("damping", ph.zeta && *ph.zeta != p.zeta);
    conflict("kn-level", ph.k_n && *ph.k_n * st.sigma3 != p.k_n);
    conflict("kt-ratio", ph.kt_ratio && *ph.kt_ratio != p.kt_ratio);
    conflict("integrator", ph.integrator && *ph.integrator != p.integrator);
    conflict("damping-mode", ph.damping && *ph.damping != p.damping);
    conflict("gamma-n", ph.gamma_n && *ph.gamma_n != p.gamma_n);
    conflict("inertial", ph.inertial && *ph.inertial != st.inertial);
    conflict("sigma3", ph.sigma3 && *ph.sigma3 != st.sigma3);
    conflict("cell-mass", ph.cell_mass && *ph.cell_mass != sys.cx.mass);
    conflict("skin", ph.skin && *ph.skin != p.skin);
    conflict("dt-factor", ph.dt_factor && time_step_from_factor(*ph.dt_factor, min_radius(sys), p.k_n) != p.dt);
    conflict("strain-per-step", ph.strain_per_step && *ph.strain_per_step / st.strain_rate != p.dt);
    (void)mean_diameter;
}

std::vector<double> BiaxialRun::row() const
{
    const Observables& o = sys.observables();
    const double e1 = eps1(), e2 = eps2();
    const double n = static_cast<double>(sys.size());
    return {static_cast<double>(sys.step), sys.time, e1, e2, e1 + e2, o.syy, o.sxx,
            (o.syy - st.sigma3) / st.sigma3, 2.0 * static_cast<double>(o.contacts) / n,
            o.contacts ? static_cast<double>(o.sliding) / static_cast<double>(o.contacts) : 0.0, o.ke};
}

void BiaxialRun::write_checkpoint(const std::string& path) const
{
    const std::string bytes = encode_checkpoint(sys, st);
    io::write_atomically(path, [&](std::ostream& os) { os.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); }, true);
}

void BiaxialRun::write_curve(const std::string& path) const
{
    io::Output out(path);
    io::TableWriter t(out.stream(), curve_columns);
    const Params& p = sys.params();
    t.meta("n", std::vector<double>{static_cast<double>(sys.size())});
    t.meta("integrator", integrator_name(p.integrator));
    t.meta("dt", std::vector<double>{p.dt});
    t.meta("strain_per_step", std::vector<double>{sys.cy.de});
    t.meta("inertial", std::vector<double>{st.inertial});
    t.meta("mu", std::vector<double>{p.mu});
    t.meta("kn", std::vector<double>{p.k_n});
    t.meta("kt_ratio", std::vector<double>{p.kt_ratio});
    t.meta("damping", std::vector<double>{p.zeta});
    // Only in rate mode, so that per-pair tables (the default) read as before.
    if (p.damping == Damping::rate) {
        t.meta("damping_mode", damping_name(p.damping));
        t.meta("gamma_n", std::vector<double>{p.gamma_n});
    }
    t.meta("sigma3", std::vector<double>{st.sigma3});
    t.meta("cell_mass", std::vector<double>{sys.cx.mass});
    t.meta("cell", std::vector<double>{sys.reference.lx(), sys.reference.ly()});
    for (std::size_t k = 0; k + 11 <= m_curve.size(); k += 11) t.row(m_curve.data() + k);
    t.finish();
    out.commit();
}

void BiaxialRun::run(const BiaxialOutputs& out, const std::function<void(const std::string&)>& progress,
                     const volatile std::sig_atomic_t* stop)
{
    if (!(out.curve_every > 0)) throw UsageError("--curve-every must be positive");
    // The run against its outputs, before any work: a hostile interval or strain per step
    // must be an error now, not a run that never ends.
    {
        const double e = eps1(), remaining = out.until - e, span = std::max(std::abs(remaining), std::abs(e));
        auto count_check = [&](const char* option, double every, double limit, const char* what) {
            if (every > 0 && span / every > limit)
                throw UsageError(std::string("--") + option + " " + io::to_text(every) + " would write about " +
                                 rough(span / every) + " " + what + " (more than " + rough(limit) + ")");
        };
        count_check("curve-every", out.curve_every, max_curve_rows, "curve rows");
        count_check("checkpoint-every", out.checkpoint_every, max_checkpoints, "checkpoints");
        if (remaining > 0 && remaining / sys.cy.de > max_steps)
            throw Failure("reaching eps1 " + io::to_text(out.until) + " from " + io::to_text(e) + " takes about " +
                          rough(remaining / sys.cy.de) + " steps at a strain per step of " + io::to_text(sys.cy.de) +
                          " (more than " + rough(max_steps) + ")");
    }
    if (m_resumed && out.snap_text.empty()) {
        std::string pending;
        for (const auto& t : st.targets)
            if (!t.b_done) pending += (pending.empty() ? "" : ",") + t.text;
        if (!pending.empty())
            throw UsageError("the checkpoint has snapshot targets not written yet (" + pending +
                             "): give --snap-at " + pending + " (and --snap-dir) again to write them");
    }
    if (!m_resumed && st.rows.empty()) {
        auto r = row();
        st.rows.insert(st.rows.end(), r.begin(), r.end());
    }
    // Snapshot targets: carry the state of those the checkpoint knows.
    std::vector<SnapTarget> targets;
    for (std::size_t k = 0; k < out.snap_text.size(); ++k) {
        SnapTarget t;
        t.text = out.snap_text[k];
        t.value = out.snap_values[k];
        bool known = false;
        for (const auto& old : st.targets)
            if (old.text == t.text) {
                t = old;
                known = true;
            }
        if (!known && m_resumed && eps1() >= t.value)
            throw UsageError("snapshot target " + t.text + " is below the checkpoint's axial strain " +
                             io::to_text(eps1()) + "; resume from an earlier checkpoint");
        // A fresh run from a strained configuration (one with a reference box) starts above 0.
        if (!known && !m_resumed && eps1() >= t.value)
            throw UsageError("snapshot target " + t.text + " is not above the configuration's axial strain " +
                             io::to_text(eps1()));
        targets.push_back(t);
    }
    // Targets of the checkpoint not asked for again are kept (their state is part of the run).
    for (const auto& old : st.targets) {
        bool asked = false;
        for (const auto& t : targets) asked = asked || t.text == old.text;
        if (!asked) targets.push_back(old);
    }
    st.targets = targets;
    std::vector<bool> active(st.targets.size(), false);
    for (std::size_t k = 0; k < st.targets.size(); ++k)
        for (const auto& txt : out.snap_text) active[k] = active[k] || st.targets[k].text == txt;

    std::vector<IndexRow> snap_rows;
    const std::string snap_index = out.snap_dir.empty() ? "" : join(out.snap_dir, "index.txt");
    if (!out.snap_text.empty()) {
        make_dir(out.snap_dir);
        if (m_resumed)
            for (auto& r : read_index(snap_index))
                if (r.step <= sys.step) snap_rows.push_back(r);
    }
    if (!out.keep_dir.empty()) {
        make_dir(out.keep_dir);
        // Kept checkpoints are named by step, so a killed run's temporaries are not
        // replaced by a later write of the same name: clear them here.
        io::remove_stale_temporaries(join(out.keep_dir, ""), [](const std::string& name) {
            return name == "index.txt" || (name.rfind("ckpt-", 0) == 0 && name.size() > 10 &&
                                           name.compare(name.size() - 5, 5, ".ckpt") == 0);
        });
    }
    // A run that fails removes the rolling checkpoint it created (one that was already
    // there, say the one resumed from, stays: it is a valid earlier state).
    const bool checkpoint_existed = !out.checkpoint_path.empty() && std::filesystem::exists(out.checkpoint_path);
    bool checkpoint_written = false;

    auto checkpoint_now = [&] {
        if (out.checkpoint_path.empty()) return;
        write_checkpoint(out.checkpoint_path);
        checkpoint_written = true;
        if (!out.keep_dir.empty()) {
            char name[64];
            std::snprintf(name, sizeof name, "ckpt-%012lld.ckpt", static_cast<long long>(sys.step));
            write_checkpoint(join(out.keep_dir, name));
            const std::string idx = join(out.keep_dir, "index.txt");
            std::vector<IndexRow> rows;
            for (auto& r : read_index(idx))
                if (r.file != name) rows.push_back(r);
            rows.push_back({name, eps1(), sys.step, ""});
            write_index(idx, rows, "# file eps1 step");
        }
    };
    auto snapshot = [&](SnapTarget& t, const char* role) {
        const std::string file = t.text + "_" + role + ".gran";
        io::write_configuration(join(out.snap_dir, file), sys.configuration(), io::ConfigFormat::binary);
        snap_rows.push_back({file, eps1(), sys.step, t.text + " " + role});
        write_index(snap_index, snap_rows, "# file eps1 step target role");
    };

    std::int64_t next_curve = next_multiple(eps1(), out.curve_every);
    std::int64_t next_ckpt = out.checkpoint_every > 0 ? next_multiple(eps1(), out.checkpoint_every) : 0;
    auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    const std::int64_t step_begin = sys.step;
    const double eps_begin = eps1();
    // Whether a step ending at strain e is followed by a read of the grains: a snapshot, a
    // checkpoint (periodic, on a signal, at the end). The other steps let their grain pass
    // predict the next one (System::advance); the curve's rows need only the observables.
    auto grains_read_after = [&](const System&) {
        const double e = eps1();
        if (e >= out.until || (stop && *stop)) return true;
        if (out.checkpoint_every > 0 && e >= static_cast<double>(next_ckpt) * out.checkpoint_every) return true;
        for (std::size_t k = 0; k < st.targets.size(); ++k) {
            const SnapTarget& t = st.targets[k];
            if (active[k] && ((!t.a_done && e >= t.value) || (t.a_done && !t.b_done && e >= t.eps1_a + out.window)))
                return true;
        }
        return false;
    };
    const StepObserver observer = grains_read_after;
    try {
        while (eps1() < out.until) {
            sys.advance(observer);
            const double e = eps1();
            if (e >= static_cast<double>(next_curve) * out.curve_every) {
                auto r = row();
                st.rows.insert(st.rows.end(), r.begin(), r.end());
                next_curve = next_multiple(e, out.curve_every);
            }
            for (std::size_t k = 0; k < st.targets.size(); ++k) {
                SnapTarget& t = st.targets[k];
                if (!t.a_done && e >= t.value) {
                    t.a_done = true;
                    t.eps1_a = e;
                    if (active[k]) snapshot(t, "a");
                } else if (t.a_done && !t.b_done && e >= t.eps1_a + out.window) {
                    t.b_done = true;
                    if (active[k]) snapshot(t, "b");
                }
            }
            if (out.checkpoint_every > 0 && e >= static_cast<double>(next_ckpt) * out.checkpoint_every) {
                checkpoint_now();
                next_ckpt = next_multiple(e, out.checkpoint_every);
            }
            if (stop && *stop && !sys.ahead()) { // (ahead: the next step is observed, then this branch)
                const int sig = *stop;
                checkpoint_now();
                throw Interrupted(sig, "interrupted at step " + std::to_string(sys.step) + " (eps1 " + io::to_text(e) + ")" +
                                           (out.checkpoint_path.empty() ? "" : "; checkpoint written to " + out.checkpoint_path));
            }
            if (progress && (sys.step & 255) == 0) {
                auto now = std::chrono::steady_clock::now();
                if (now - last > std::chrono::milliseconds(500)) {
                    last = now;
                    const double secs = std::chrono::duration<double>(now - t0).count();
                    // Fraction of the way from the start of this run to --until; the time left
                    // assumes the rate so far (the strain per step is constant).
                    const double frac = out.until > eps_begin ? (e - eps_begin) / (out.until - eps_begin) : 1.0;
                    std::ostringstream line;
                    line.precision(4);
                    line << "eps1 " << e << " of " << out.until << " (" << std::fixed << std::setprecision(1)
                         << 100 * frac << "%)" << std::defaultfloat << std::setprecision(4) << "  left "
                         << duration_text(frac > 0 ? secs * (1 - frac) / frac : 0) << "  tau "
                         << (sys.observables().syy - st.sigma3) / st.sigma3 << "  epsv " << e + eps2() << "  "
                         << static_cast<double>(sys.step - step_begin) / secs << " steps/s";
                    if (omp_get_max_threads() > 1) line << "  threads " << sys.threads_last_step();
                    progress(line.str());
                }
            }
        }
    } catch (const Interrupted&) {
        throw;
    } catch (...) {
        if (checkpoint_written && !checkpoint_existed) std::remove(out.checkpoint_path.c_str());
        throw;
    }
    m_curve = st.rows;
    if (m_curve.empty() || m_curve[m_curve.size() - 11] != static_cast<double>(sys.step)) {
        auto r = row();
        m_curve.insert(m_curve.end(), r.begin(), r.end());
    }
    checkpoint_now();
}

} // namespace gran::dem
