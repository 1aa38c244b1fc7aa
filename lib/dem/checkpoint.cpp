// Layout (version 1, little-endian):
//   char[8] "GRANCKPT", u32 version, u32 flags (0), u64 total size in bytes,
//   then the fields in the order of encode() below: scalars raw, arrays as
//   u64 count + raw elements, strings as u64 length + bytes,
//   u64 checksum: FNV-1a over the preceding bytes as 64-bit words (tail zero-padded).
#include "dem/checkpoint.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "core/error.hpp"
#include "io/checksum.hpp"

namespace gran::dem {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

namespace {

constexpr std::uint32_t version = 1;

struct Writer {
    std::string s;
    template <class T> void put(const T& v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }
    template <class T> void vec(const std::vector<T>& v)
    {
        put(static_cast<std::uint64_t>(v.size()));
        s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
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
        std::memcpy(v.data(), d.data() + pos, n * sizeof(T));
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

template <class IO, class P> void params(IO& io, P& p)
{
    io.get_or_put(p.k_n); io.get_or_put(p.kt_ratio); io.get_or_put(p.zeta); io.get_or_put(p.mu);
    io.get_or_put(p.dt); io.get_or_put(p.skin); io.get_or_put(p.max_overlap); io.get_or_put(p.max_ke);
    io.get_or_put(p.integrator);
    std::uint8_t sort = p.sort;
    io.get_or_put(sort);
    if constexpr (!std::is_const_v<P>) p.sort = sort;
}

template <class IO, class O> void observables(IO& io, O& o)
{
    io.get_or_put(o.sxx); io.get_or_put(o.syy); io.get_or_put(o.sxy);
    io.get_or_put(o.sxx_c); io.get_or_put(o.syy_c); io.get_or_put(o.sxy_c);
    io.get_or_put(o.ke); io.get_or_put(o.elastic); io.get_or_put(o.contacts); io.get_or_put(o.sliding);
    io.get_or_put(o.sum_fn); io.get_or_put(o.sum_unbalanced);
}

} // namespace

bool is_checkpoint(std::string_view data) { return data.substr(0, 8) == checkpoint_magic; }

std::string encode_checkpoint(const System& s, const BiaxialState& b)
{
    Writer w;
    PutAdapter io{w};
    w.s.append(checkpoint_magic);
    w.put(version);
    w.put(std::uint32_t{0});
    w.put(std::uint64_t{0}); // total size, patched below
    params(io, s.p);
    w.put(s.xlo); w.put(s.ylo);
    axis(io, s.cx);
    axis(io, s.cy);
    for (double v : {s.reference.xlo, s.reference.xhi, s.reference.ylo, s.reference.yhi}) w.put(v);
    w.put(s.step); w.put(s.time);
    const SystemArrays g = s.save_arrays();
    w.put(static_cast<std::uint64_t>(s.size()));
    w.put(static_cast<std::uint64_t>(g.pi.size()));
    w.vec(g.id); w.vec(g.type); w.vec(g.imx); w.vec(g.imy);
    for (const auto* v : {&g.a, &g.inv_m, &g.inv_I, &g.sx, &g.sy, &g.vx, &g.vy, &g.w, &g.d.ax, &g.d.ay, &g.d.aw,
                          &g.d.jx, &g.d.jy, &g.d.jw, &g.bsx, &g.bsy})
        w.vec(*v);
    w.put(g.build_Lx); w.put(g.build_Ly);
    w.vec(g.pi); w.vec(g.pj); w.vec(g.pft);
    observables(io, s.obs);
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
    if (ver != version) r.fail("unsupported checkpoint version " + std::to_string(ver) + " (this reader knows 1)");
    if (total != data.size())
        r.fail("checkpoint size mismatch: header says " + std::to_string(total) + " bytes, file has " +
               std::to_string(data.size()));
    std::uint64_t stored;
    std::memcpy(&stored, data.data() + data.size() - 8, 8);
    if (stored != io::checksum64(data.data(), data.size() - 8)) r.fail("checkpoint checksum mismatch (corrupt file)");
    r.d = data.substr(0, data.size() - 8);
    params(io, s.p);
    if (static_cast<std::uint32_t>(s.p.integrator) > 1) r.fail("unknown integrator in checkpoint");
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
    observables(io, s.obs);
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
    // Sanity: indices in range, pairs sorted by first index, finite state.
    for (std::uint64_t k = 0; k < np; ++k) {
        if (g.pi[k] < 0 || g.pj[k] < 0 || static_cast<std::uint64_t>(g.pi[k]) >= n ||
            static_cast<std::uint64_t>(g.pj[k]) >= n || g.pi[k] >= g.pj[k] || (k && g.pi[k] < g.pi[k - 1]))
            r.fail("checkpoint neighbour list is inconsistent");
    }
    for (std::uint64_t i = 0; i < n; ++i)
        if (!(g.a[i] > 0) || !std::isfinite(g.sx[i] + g.sy[i] + g.vx[i] + g.vy[i] + g.w[i]))
            r.fail("checkpoint grain state is not finite");
    if (!(s.cx.L > 0 && s.cy.L > 0 && s.p.dt > 0)) r.fail("checkpoint cell or time step is not positive");
    if (b.rows.size() % 11) r.fail("checkpoint curve rows are ragged");
    s.restore_arrays(std::move(g));
}

} // namespace gran::dem
