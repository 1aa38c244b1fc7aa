// Layout (version 2, little-endian):
//   char[8] "GRANCKPT", u32 version, u32 flags (0), u64 total size in bytes,
//   then the fields in the order of encode() below: scalars raw, arrays as
//   u64 count + raw elements, strings as u64 length + bytes,
//   u64 checksum: FNV-1a over the preceding bytes as 64-bit words (tail zero-padded).
// Version 2 adds u32 damping (0 per-pair, 1 rate) and f64 gamma_n after the other
// parameters; version 1 files (without them) are still read, as per-pair damping.
#include "dem/checkpoint.hpp"

#include <bit>
#include <cmath>
#include <algorithm>
#include <cstring>
#include <limits>
#include <tuple>
#include <unordered_set>
#include <type_traits>

#include "core/error.hpp"
#include "io/checksum.hpp"
#include "io/numbers.hpp"

namespace gran::dem {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

namespace {

constexpr std::uint32_t version = 2;
constexpr std::uint32_t oldest_version = 1; // still read: per-pair damping, no gamma_n

struct Writer {
    std::string s;
    template <class T> void put(const T& v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }
    template <class T> void vec(const std::vector<T>& v)
    {
        put(static_cast<std::uint64_t>(v.size()));
        if (!v.empty()) s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    void str(const std::string& v)
    {
        put(static_cast<std::uint64_t>(v.size()));
        s.append(v);
    }
};

struct Reader {
    std::string_view d;
    const std::string& source;
    std::size_t pos = 0;
    [[noreturn]] void fail(const std::string& what) const { throw InputError(source, 0, what); }
    void need(std::size_t bytes) const
    {
        if (bytes > d.size() - pos) fail("truncated checkpoint");
    }
    template <class T> void get(T& v)
    {
        need(sizeof v);
        std::memcpy(&v, d.data() + pos, sizeof v);
        pos += sizeof v;
    }
    template <class T> void vec(std::vector<T>& v, std::uint64_t expected)
    {
        std::uint64_t n;
        get(n);
        if (n != expected) fail("checkpoint array has " + std::to_string(n) + " entries, expected " + std::to_string(expected));
        need(n * sizeof(T));
        v.resize(n);
        // An empty vector's data() may be null, and memcpy(nullptr, p, 0) is undefined.
        if (n) std::memcpy(v.data(), d.data() + pos, n * sizeof(T));
        pos += n * sizeof(T);
    }
    void str(std::string& v)
    {
        std::uint64_t n;
        get(n);
        need(n);
        v.assign(d.data() + pos, n);
        pos += n;
    }
};

template <class IO, class S> void axis(IO& io, S& c)
{
    io.get_or_put(c.mode); io.get_or_put(c.L); io.get_or_put(c.L1); io.get_or_put(c.L2); io.get_or_put(c.L3);
    io.get_or_put(c.L_ref); io.get_or_put(c.e0); io.get_or_put(c.step0); io.get_or_put(c.de);
    io.get_or_put(c.target); io.get_or_put(c.mass); io.get_or_put(c.gain);
}

struct PutAdapter {
    Writer& w;
    template <class T> void get_or_put(const T& v) { w.put(v); }
};
struct GetAdapter {
    Reader& r;
    template <class T> void get_or_put(T& v) { r.get(v); }
};

template <class IO, class P> void params(IO& io, P& p, std::uint32_t ver)
{
    io.get_or_put(p.k_n); io.get_or_put(p.kt_ratio); io.get_or_put(p.zeta); io.get_or_put(p.mu);
    io.get_or_put(p.dt); io.get_or_put(p.skin); io.get_or_put(p.max_overlap); io.get_or_put(p.max_ke);
    io.get_or_put(p.integrator);
    std::uint8_t sort = p.sort;
    io.get_or_put(sort);
    if constexpr (!std::is_const_v<P>) p.sort = sort;
    if (ver >= 2) {
        io.get_or_put(p.damping);
        io.get_or_put(p.gamma_n);
    } else if constexpr (!std::is_const_v<P>) {
        p.damping = Damping::per_pair;
        p.gamma_n = 0;
    }
}

template <class IO, class O> void observables(IO& io, O& o)
{
    io.get_or_put(o.sxx); io.get_or_put(o.syy); io.get_or_put(o.sxy);
    io.get_or_put(o.sxx_c); io.get_or_put(o.syy_c); io.get_or_put(o.sxy_c);
    io.get_or_put(o.ke); io.get_or_put(o.elastic); io.get_or_put(o.contacts); io.get_or_put(o.sliding);
    io.get_or_put(o.sum_fn); io.get_or_put(o.sum_unbalanced);
}

/// A reason (naming the field) why a decoded state cannot be run, or "" when it can.
/// The same checks guard the writer, so no checkpoint that fails them is ever written.
std::string state_problem(const System& s, const SystemArrays& g, const BiaxialState& b)
{
    auto field = [](const std::string& name, const std::string& what) {
        return "checkpoint field '" + name + "' " + what;
    };
    auto finite = [](double v) { return std::isfinite(v); };
    auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
    const Params& p = s.params();
    for (auto [name, v] : {std::pair{"k_n", p.k_n}, {"dt", p.dt}, {"skin", p.skin}, {"max_overlap", p.max_overlap},
                           {"max_ke", p.max_ke}})
        if (!positive(v)) return field(name, "must be positive and finite (got " + io::to_text(v) + ")");
    for (auto [name, v] : {std::pair{"kt_ratio", p.kt_ratio}, {"zeta", p.zeta}, {"mu", p.mu}, {"gamma_n", p.gamma_n}})
        if (!non_negative(v)) return field(name, "must be non-negative and finite (got " + io::to_text(v) + ")");
    if (p.damping != Damping::per_pair && p.damping != Damping::rate)
        return field("damping", "is not a known damping mode (got " +
                                    std::to_string(static_cast<std::uint32_t>(p.damping)) + "; 0 per-pair, 1 rate)");
    if (!finite(s.xlo) || !finite(s.ylo)) return field("xlo/ylo", "is not finite");
    // The biaxial protocol: L_y under the strain-rate schedule, L_x under the cell mass.
    if (s.cy.mode != CellAxis::Mode::strain_rate) return field("cy.mode", "is not the biaxial strain-rate mode");
    if (s.cx.mode != CellAxis::Mode::stress_mass) return field("cx.mode", "is not the biaxial cell-mass mode");
    for (auto [axis, c] : {std::pair{"cx.", &s.cx}, {"cy.", &s.cy}}) {
        const std::string a = axis;
        for (auto [name, v] : {std::pair{"L", c->L}, {"L_ref", c->L_ref}, {"mass", c->mass}})
            if (!positive(v)) return field(a + name, "must be positive and finite (got " + io::to_text(v) + ")");
        for (auto [name, v] : {std::pair{"L1", c->L1}, {"L2", c->L2}, {"L3", c->L3}, {"e0", c->e0}, {"de", c->de},
                               {"target", c->target}, {"gain", c->gain}})
            if (!finite(v)) return field(a + name, "is not finite");
    }
    // A strain per step below 1e-15 never reaches any strain in a run's lifetime (the
    // method's is 8.5e-9); above 1e-2 one step would crush the cell.
    if (!(s.cy.de >= 1e-15 && s.cy.de <= 1e-2))
        return field("cy.de", "(strain per step) must be in [1e-15, 1e-2] (got " + io::to_text(s.cy.de) + ")");
    if (!(s.cx.target > 0)) return field("cx.target", "(lateral stress) must be positive");
    for (auto [name, v] : {std::pair{"reference.xlo", s.reference.xlo}, {"reference.xhi", s.reference.xhi},
                           {"reference.ylo", s.reference.ylo}, {"reference.yhi", s.reference.yhi}})
        if (!finite(v)) return field(name, "is not finite");
    if (!(s.reference.lx() > 0 && s.reference.ly() > 0 && finite(s.reference.lx()) && finite(s.reference.ly())))
        return field("reference", "box is inverted, empty or infinite");
    // Step counters stay far below 2^53 (exact as doubles; no overflow in step + 1 - step0).
    constexpr std::int64_t max_step = std::int64_t{1} << 53;
    if (s.step < 0 || s.step > max_step) return field("step", "is out of range (got " + std::to_string(s.step) + ")");
    if (s.cy.step0 < 0 || s.cy.step0 > s.step || s.cx.step0 < 0 || s.cx.step0 > s.step)
        return field("step0", "is out of range (negative or beyond the step counter)");
    if (g.rebuilds < 0) return field("rebuilds", "is negative");
    if (!non_negative(s.time)) return field("time", "must be non-negative and finite");
    if (!positive(g.build_Lx) || !positive(g.build_Ly)) return field("build_Lx/build_Ly", "must be positive and finite");
    const std::size_t n = g.id.size();
    if (n == 0) return field("id", "holds no grains");
    std::unordered_set<std::int64_t> ids;
    ids.reserve(2 * n);
    for (std::size_t i = 0; i < n; ++i)
        if (!ids.insert(g.id[i]).second) return field("id", "repeats grain " + std::to_string(g.id[i]));
    const double dmax = 2 * *std::max_element(g.a.begin(), g.a.end());
    if (!(dmax < s.cx.L && dmax < s.cy.L)) return field("a", "(radius) is not small against the cell");
    // A biaxial test changes an edge by tens of per cent, and its grains fill most of the
    // cell (a dense packing, about 0.84): a cell of 1e299 would leave them a gas.
    for (auto [axis, L, L0] : {std::tuple{"cx.L", s.cx.L, s.reference.lx()}, {"cy.L", s.cy.L, s.reference.ly()},
                               {"cy.L_ref", s.cy.L_ref, s.reference.ly()}})
        if (!(L <= 2 * L0 && L >= 0.5 * L0))
            return field(axis, "(cell edge) is not within a factor 2 of the reference box's (got " + io::to_text(L) +
                                   " against " + io::to_text(L0) + ")");
    double filled = 0;
    for (double a : g.a) filled += std::acos(-1.0) * a * a;
    const double fraction = filled / (s.cx.L * s.cy.L);
    if (!(fraction >= 0.05 && fraction <= 1))
        return field("cx.L/cy.L", "leave the grains a fraction " + io::to_text(fraction) +
                                      " of the cell: not a packing (a dense one fills about 0.84)");
    const std::pair<const char*, const std::vector<double>*> arrays[] = {
        {"a", &g.a},   {"inv_m", &g.inv_m}, {"inv_I", &g.inv_I}, {"sx", &g.sx}, {"sy", &g.sy}, {"vx", &g.vx},
        {"vy", &g.vy}, {"w", &g.w},         {"ax", &g.d.ax},       {"ay", &g.d.ay}, {"aw", &g.d.aw}, {"jx", &g.d.jx},
        {"jy", &g.d.jy}, {"jw", &g.d.jw},       {"bsx", &g.bsx},     {"bsy", &g.bsy}};
    for (const auto& [name, v] : arrays) {
        const bool must_be_positive = v == &g.a || v == &g.inv_m || v == &g.inv_I;
        // Reduced positions are wrapped into [0, 1) at each rebuild and drift by at most
        // half the skin between rebuilds; the build positions are exactly wrapped.
        const bool reduced = v == &g.sx || v == &g.sy, built = v == &g.bsx || v == &g.bsy;
        for (std::size_t i = 0; i < n; ++i) {
            const double x = (*v)[i];
            const std::string at = " (entry " + std::to_string(i) + ", grain " + std::to_string(g.id[i]) + ")";
            if (!finite(x)) return field(name, "is not finite" + at);
            if (must_be_positive && !(x > 0)) return field(name, "must be positive" + at);
            if (reduced && !(x >= -1 && x <= 2)) return field(name, "(reduced coordinate) is outside the cell" + at);
            if (built && !(x >= 0 && x <= 1)) return field(name, "(reduced coordinate) is outside [0, 1]" + at);
        }
    }
    // Finite is not enough: the predictor must keep every grain near the cell, and the
    // cell near its size, over a step (a velocity of 1e300 would send a reduced
    // coordinate beyond any image counter before the instability checks run).
    const double dt = p.dt, dt2h = 0.5 * dt * dt, dt3s = dt * dt * dt / 6;
    for (std::size_t i = 0; i < n; ++i) {
        const double mx = std::abs(g.vx[i]) * dt + std::abs(g.d.ax[i]) * dt2h + std::abs(g.d.jx[i]) * dt3s;
        const double my = std::abs(g.vy[i]) * dt + std::abs(g.d.ay[i]) * dt2h + std::abs(g.d.jy[i]) * dt3s;
        if (!(mx <= 0.1 * s.cx.L && my <= 0.1 * s.cy.L))
            return field(mx <= 0.1 * s.cx.L ? "vy/ay/jy" : "vx/ax/jx",
                         "would move grain " + std::to_string(g.id[i]) + " by more than a tenth of the cell in one step");
    }
    const double dL = std::abs(s.cx.L1) * dt + std::abs(s.cx.L2) * dt2h + std::abs(s.cx.L3) * dt3s;
    if (!(dL <= 0.01 * s.cx.L)) return field("cx.L1/L2/L3", "would change the cell by more than 1 % in one step");
    // Image counters leave room for the wrap of the next rebuild.
    constexpr std::int32_t max_image = std::numeric_limits<std::int32_t>::max() - 2;
    for (std::size_t i = 0; i < n; ++i)
        if (g.imx[i] < -max_image || g.imx[i] > max_image || g.imy[i] < -max_image || g.imy[i] > max_image)
            return field("imx/imy", "(image counter) is out of range (grain " + std::to_string(g.id[i]) + ")");
    for (std::size_t k = 0; k < g.pft.size(); ++k)
        if (!finite(g.pft[k])) return field("pft", "(tangential force) is not finite (pair " + std::to_string(k) + ")");
    const Observables& o = s.observables();
    for (auto [name, v] : {std::pair{"obs.sxx", o.sxx}, {"obs.syy", o.syy}, {"obs.sxy", o.sxy}, {"obs.sxx_c", o.sxx_c},
                           {"obs.syy_c", o.syy_c}, {"obs.sxy_c", o.sxy_c}, {"obs.ke", o.ke}, {"obs.elastic", o.elastic},
                           {"obs.sum_fn", o.sum_fn}, {"obs.sum_unbalanced", o.sum_unbalanced}})
        if (!finite(v)) return field(name, "is not finite");
    const auto np = static_cast<std::int64_t>(g.pi.size());
    if (o.contacts < 0 || o.contacts > np || o.sliding < 0 || o.sliding > o.contacts)
        return field("obs.contacts/obs.sliding", "is out of range");
    for (auto [name, v] : {std::pair{"inertial", b.inertial}, {"sigma3", b.sigma3}})
        if (!positive(v)) return field(name, "must be positive and finite (got " + io::to_text(v) + ")");
    // Only compared with on resume (the schedule itself is cy.de).
    if (!non_negative(b.strain_rate)) return field("strain_rate", "must be non-negative and finite");
    if (b.rows.size() % 11) return field("rows", "(curve rows) is ragged");
    for (std::size_t k = 0; k < b.rows.size(); ++k)
        if (!finite(b.rows[k])) return field("rows", "(curve rows) is not finite (row " + std::to_string(k / 11 + 1) + ")");
    for (std::size_t k = 0; k < b.targets.size(); ++k) {
        const SnapTarget& t = b.targets[k];
        const std::string at = " (target " + std::to_string(k + 1) + ")";
        if (t.text.empty() || t.text.size() > 64 || t.text.find_first_of("/\\ \t\n\0", 0, 6) != std::string::npos)
            return field("targets.text", "is not a plain number" + at);
        if (!finite(t.value) || !finite(t.eps1_a)) return field("targets.value", "is not finite" + at);
        if (t.b_done && !t.a_done) return field("targets.b_done", "is set without a_done" + at);
        for (std::size_t m = 0; m < k; ++m)
            if (b.targets[m].text == t.text) return field("targets.text", "repeats " + t.text);
    }
    return "";
}

} // namespace

bool is_checkpoint(std::string_view data) { return data.substr(0, 8) == checkpoint_magic; }

std::string encode_checkpoint(const System& s, const BiaxialState& b)
{
    const SystemArrays g = s.save_arrays();
    const std::string problem = state_problem(s, g, b);
    if (!problem.empty()) throw Failure("refusing to write a checkpoint: " + problem);
    Writer w;
    PutAdapter io{w};
    w.s.append(checkpoint_magic);
    w.put(version);
    w.put(std::uint32_t{0});
    w.put(std::uint64_t{0}); // total size, patched below
    params(io, s.params(), version);
    w.put(s.xlo); w.put(s.ylo);
    axis(io, s.cx);
    axis(io, s.cy);
    for (double v : {s.reference.xlo, s.reference.xhi, s.reference.ylo, s.reference.yhi}) w.put(v);
    w.put(s.step); w.put(s.time);
    w.put(static_cast<std::uint64_t>(s.size()));
    w.put(static_cast<std::uint64_t>(g.pi.size()));
    w.vec(g.id); w.vec(g.type); w.vec(g.imx); w.vec(g.imy);
    for (const auto* v : {&g.a, &g.inv_m, &g.inv_I, &g.sx, &g.sy, &g.vx, &g.vy, &g.w, &g.d.ax, &g.d.ay, &g.d.aw,
                          &g.d.jx, &g.d.jy, &g.d.jw, &g.bsx, &g.bsy})
        w.vec(*v);
    w.put(g.build_Lx); w.put(g.build_Ly);
    w.vec(g.pi); w.vec(g.pj); w.vec(g.pft);
    observables(io, s.observables());
    w.put(g.rebuilds);
    // protocol
    w.put(b.inertial); w.put(b.sigma3); w.put(b.strain_rate);
    w.put(static_cast<std::uint64_t>(b.rows.size()));
    w.vec(b.rows);
    w.put(static_cast<std::uint64_t>(b.targets.size()));
    for (const auto& t : b.targets) {
        w.str(t.text);
        w.put(t.value);
        w.put(static_cast<std::uint8_t>(t.a_done));
        w.put(static_cast<std::uint8_t>(t.b_done));
        w.put(t.eps1_a);
    }
    const std::uint64_t total = w.s.size() + 8;
    std::memcpy(w.s.data() + 16, &total, 8);
    w.put(io::checksum64(w.s.data(), w.s.size()));
    return std::move(w.s);
}

void decode_checkpoint(std::string_view data, const std::string& source, System& s, BiaxialState& b)
{
    Reader r{data, source};
    GetAdapter io{r};
    if (data.size() < 32 || !is_checkpoint(data)) r.fail("not a checkpoint (bad magic)");
    r.pos = 8;
    std::uint32_t ver, flags;
    std::uint64_t total;
    r.get(ver);
    r.get(flags);
    r.get(total);
    if (ver < oldest_version || ver > version)
        r.fail("unsupported checkpoint version " + std::to_string(ver) + " (this reader knows 1 and 2)");
    if (total != data.size())
        r.fail("checkpoint size mismatch: header says " + std::to_string(total) + " bytes, file has " +
               std::to_string(data.size()));
    std::uint64_t stored;
    std::memcpy(&stored, data.data() + data.size() - 8, 8);
    if (stored != io::checksum64(data.data(), data.size() - 8)) r.fail("checkpoint checksum mismatch (corrupt file)");
    r.d = data.substr(0, data.size() - 8);
    Params p;
    params(io, p, ver);
    if (static_cast<std::uint32_t>(p.integrator) > 1) r.fail("unknown integrator in checkpoint");
    s.set_params(p);
    r.get(s.xlo); r.get(s.ylo);
    axis(io, s.cx);
    axis(io, s.cy);
    if (static_cast<std::uint32_t>(s.cx.mode) > 3 || static_cast<std::uint32_t>(s.cy.mode) > 3)
        r.fail("unknown cell mode in checkpoint");
    r.get(s.reference.xlo); r.get(s.reference.xhi); r.get(s.reference.ylo); r.get(s.reference.yhi);
    r.get(s.step); r.get(s.time);
    std::uint64_t n, np;
    r.get(n);
    r.get(np);
    if (n > data.size() || np > data.size()) r.fail("checkpoint counts exceed the file size");
    SystemArrays g;
    r.vec(g.id, n); r.vec(g.type, n); r.vec(g.imx, n); r.vec(g.imy, n);
    for (auto* v : {&g.a, &g.inv_m, &g.inv_I, &g.sx, &g.sy, &g.vx, &g.vy, &g.w, &g.d.ax, &g.d.ay, &g.d.aw, &g.d.jx,
                    &g.d.jy, &g.d.jw, &g.bsx, &g.bsy})
        r.vec(*v, n);
    r.get(g.build_Lx); r.get(g.build_Ly);
    r.vec(g.pi, np); r.vec(g.pj, np); r.vec(g.pft, np);
    Observables o;
    observables(io, o);
    s.restore_observables(o);
    r.get(g.rebuilds);
    r.get(b.inertial); r.get(b.sigma3); r.get(b.strain_rate);
    std::uint64_t nrows;
    r.get(nrows);
    if (nrows > data.size()) r.fail("checkpoint counts exceed the file size");
    r.vec(b.rows, nrows);
    std::uint64_t nt;
    r.get(nt);
    if (nt > data.size()) r.fail("checkpoint counts exceed the file size");
    b.targets.resize(nt);
    for (auto& t : b.targets) {
        r.str(t.text);
        r.get(t.value);
        std::uint8_t ad, bd;
        r.get(ad);
        r.get(bd);
        t.a_done = ad;
        t.b_done = bd;
        r.get(t.eps1_a);
    }
    if (r.pos != r.d.size()) r.fail("trailing bytes in checkpoint");
    // Neighbour pairs: indices in range, i < j, sorted by the first index.
    for (std::uint64_t k = 0; k < np; ++k) {
        if (g.pi[k] < 0 || g.pj[k] < 0 || static_cast<std::uint64_t>(g.pi[k]) >= n ||
            static_cast<std::uint64_t>(g.pj[k]) >= n || g.pi[k] >= g.pj[k] || (k && g.pi[k] < g.pi[k - 1]))
            r.fail("checkpoint neighbour list is inconsistent");
    }
    const std::string problem = state_problem(s, g, b);
    if (!problem.empty()) r.fail(problem);
    s.restore_arrays(std::move(g));
}

} // namespace gran::dem
