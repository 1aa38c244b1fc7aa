// The engine's data layout and the moves between its forms, one function per move, each
// with one body per instruction set (AVX-512, AVX, scalar) chosen at compile time:
//   Grain          one 64-byte record per grain (the pair loop gathers one line per grain)
//   gather_pairs   a group of `lanes` pairs' grain data into lane arrays (PairLanes)
//   GrainChunk     up to 64 consecutive grains as structure-of-arrays (load_chunk / store_chunk)
//   sum_group      the lane-interleaved incidence slots of 8 grains summed
// Everything here only moves values (and takes the differences j - i, the same operation in
// every body), so each ISA's body gives the scalar body's bits: the portable and native
// builds agree (docs/dem.md).
#pragma once
#include <cstdint>
#include <cstring>

#include "dem/integrator.hpp"

namespace gran::dem {

/// One grain as the driver stores it: the record the pair loop gathers (one cache line).
struct alignas(64) Grain : Motion {
    double a;      ///< radius
    double inv_m;  ///< 1 / mass
    double inv_I;  ///< 1 / moment of inertia
};

namespace layout {

/// The minimum image of a reduced separation: separations stay within (-1.5, 1.5) because
/// positions are wrapped into [0, 1) at every rebuild.
inline double wrap_half(double d)
{
    if (d > 0.5) d -= 1.0;
    else if (d < -0.5) d += 1.0;
    return d;
}

// The register shuffles below are GCC's __builtin_shuffle: other compilers (the fuzzers'
// clang) take the scalar paths, which give the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__AVX512F__)
#define GRAN_SHUFFLE_AVX512 1
#else
#define GRAN_SHUFFLE_AVX512 0
#endif
#if defined(__GNUC__) && !defined(__clang__) && defined(__AVX__)
#define GRAN_SHUFFLE_AVX 1
#else
#define GRAN_SHUFFLE_AVX 0
#endif

#if GRAN_SHUFFLE_AVX512
// Eight doubles as one AVX-512 register (GCC vector extension: no intrinsics, whose
// headers trip GCC 12's -Wmaybe-uninitialized).
typedef double v8d __attribute__((vector_size(64)));
typedef long long v8i __attribute__((vector_size(64)));

/// Fields 0..5 (sx sy vx vy w a) of the 8 grains G[idx[0..7]], each field as one vector:
/// the 8 records (one 64-byte line each) are loaded whole and transposed in registers,
/// 8 loads and 22 shuffles instead of 48 scalar loads and stores. Pure data movement, so
/// the values are those of the scalar gather, bit for bit.
inline void gather_fields(const Grain* G, const std::int32_t* idx, v8d f[6])
{
    static_assert(sizeof(Grain) == 64 && alignof(Grain) == 64); // fields as declared: Motion, then a
    v8d r[8];
    for (int l = 0; l < 8; ++l) std::memcpy(&r[l], &G[idx[l]], sizeof(v8d));
    // Element e of the result takes element e of the mask from (a, b) concatenated.
    const v8i lo = {0, 8, 2, 10, 4, 12, 6, 14}, hi = {1, 9, 3, 11, 5, 13, 7, 15};
    const v8i even = {0, 1, 4, 5, 8, 9, 12, 13}, odd = {2, 3, 6, 7, 10, 11, 14, 15};
    // pairs of rows interleaved, then 128-bit blocks regrouped twice
    const v8d t0 = __builtin_shuffle(r[0], r[1], lo), t1 = __builtin_shuffle(r[0], r[1], hi);
    const v8d t2 = __builtin_shuffle(r[2], r[3], lo), t3 = __builtin_shuffle(r[2], r[3], hi);
    const v8d t4 = __builtin_shuffle(r[4], r[5], lo), t5 = __builtin_shuffle(r[4], r[5], hi);
    const v8d t6 = __builtin_shuffle(r[6], r[7], lo), t7 = __builtin_shuffle(r[6], r[7], hi);
    const v8d u0 = __builtin_shuffle(t0, t2, even), u1 = __builtin_shuffle(t0, t2, odd);
    const v8d u2 = __builtin_shuffle(t1, t3, even), u3 = __builtin_shuffle(t1, t3, odd);
    const v8d u4 = __builtin_shuffle(t4, t6, even), u5 = __builtin_shuffle(t4, t6, odd);
    const v8d u6 = __builtin_shuffle(t5, t7, even), u7 = __builtin_shuffle(t5, t7, odd);
    f[0] = __builtin_shuffle(u0, u4, even); // sx
    f[4] = __builtin_shuffle(u0, u4, odd);  // w
    f[2] = __builtin_shuffle(u1, u5, even); // vx
    f[1] = __builtin_shuffle(u2, u6, even); // sy
    f[5] = __builtin_shuffle(u2, u6, odd);  // a
    f[3] = __builtin_shuffle(u3, u7, even); // vy
}
#endif

/// Consecutive grains in structure-of-arrays form: field k (Grain's order: sx sy vx vy w a
/// inv_m inv_I) of grain c0 + l is f[k][l]. The per-grain passes (predictor, corrector,
/// kinetic sums) run on it as plain loops the compiler vectorises; the values are moved,
/// never recomputed, so the results are those of a loop over the records, bit for bit.
constexpr int chunk = 64;
struct GrainChunk {
    alignas(64) double f[8][chunk];
};
static_assert(sizeof(Grain) == 8 * sizeof(double), "Grain is eight doubles");

#if GRAN_SHUFFLE_AVX512
/// r[k] (8 doubles each) becomes its transpose: element e of the new r[k] is element k of
/// the old r[e]. Three rounds of two-source shuffles; its own inverse.
inline void transpose8(v8d r[8])
{
    const v8i lo = {0, 8, 2, 10, 4, 12, 6, 14}, hi = {1, 9, 3, 11, 5, 13, 7, 15};
    const v8i lo2 = {0, 1, 8, 9, 4, 5, 12, 13}, hi2 = {2, 3, 10, 11, 6, 7, 14, 15};
    const v8i lo4 = {0, 1, 2, 3, 8, 9, 10, 11}, hi4 = {4, 5, 6, 7, 12, 13, 14, 15};
    v8d t[8], u[8];
    for (int k = 0; k < 8; k += 2) {
        t[k] = __builtin_shuffle(r[k], r[k + 1], lo);
        t[k + 1] = __builtin_shuffle(r[k], r[k + 1], hi);
    }
    // t[2q] holds fields 0 2 4 6, t[2q+1] fields 1 3 5 7, of rows 2q, 2q+1 interleaved
    for (int q = 0; q < 8; q += 4)
        for (int h = 0; h < 2; ++h) {
            u[q + h] = __builtin_shuffle(t[q + h], t[q + 2 + h], lo2);
            u[q + 2 + h] = __builtin_shuffle(t[q + h], t[q + 2 + h], hi2);
        }
    // u[q + 0..3] hold fields (0,4) (1,5) (2,6) (3,7) of rows q..q+3
    for (int h = 0; h < 4; ++h) {
        r[h] = __builtin_shuffle(u[h], u[4 + h], lo4);
        r[h + 4] = __builtin_shuffle(u[h], u[4 + h], hi4);
    }
}
#endif

#if GRAN_SHUFFLE_AVX
/// Four doubles (GCC vector extension).
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));

/// The 4 x 4 version of transpose8: element e of the new r[k] is element k of the old r[e].
inline void transpose4(v4d r[4])
{
    const v4i lo = {0, 4, 2, 6}, hi = {1, 5, 3, 7}, lo2 = {0, 1, 4, 5}, hi2 = {2, 3, 6, 7};
    const v4d t0 = __builtin_shuffle(r[0], r[1], lo), t1 = __builtin_shuffle(r[0], r[1], hi);
    const v4d t2 = __builtin_shuffle(r[2], r[3], lo), t3 = __builtin_shuffle(r[2], r[3], hi);
    r[0] = __builtin_shuffle(t0, t2, lo2);
    r[1] = __builtin_shuffle(t1, t3, lo2);
    r[2] = __builtin_shuffle(t0, t2, hi2);
    r[3] = __builtin_shuffle(t1, t3, hi2);
}
#endif

/// Moves 8-double records rec[0..m) into fields c.f[k][0..m) (to_fields) or back.
template <bool to_fields> inline void move_chunk(double* rec, int m, GrainChunk& c)
{
    int l = 0;
#if GRAN_SHUFFLE_AVX512
    for (; l + 8 <= m; l += 8) {
        v8d r[8];
        if constexpr (to_fields) std::memcpy(r, rec + 8 * l, sizeof r);
        else for (int k = 0; k < 8; ++k) std::memcpy(&r[k], &c.f[k][l], sizeof(v8d));
        transpose8(r);
        if constexpr (to_fields) for (int k = 0; k < 8; ++k) std::memcpy(&c.f[k][l], &r[k], sizeof(v8d));
        else std::memcpy(rec + 8 * l, r, sizeof r);
    }
#endif
#if GRAN_SHUFFLE_AVX // (without AVX, GCC lowers 4-double vectors badly: 2.3 times slower than scalar copies)
    // Unaligned, aliasing views of 4 doubles (the records and the fields are plain doubles).
    typedef double v4d_view __attribute__((vector_size(32), may_alias, aligned(8)));
    for (; l + 4 <= m; l += 4)
        for (int h = 0; h < 8; h += 4) { // fields h..h+3 of records l..l+3
            v4d r[4];
            for (int e = 0; e < 4; ++e)
                r[e] = to_fields ? *reinterpret_cast<const v4d_view*>(rec + 8 * (l + e) + h)
                                 : *reinterpret_cast<const v4d_view*>(&c.f[h + e][l]);
            transpose4(r);
            for (int e = 0; e < 4; ++e) {
                if constexpr (to_fields) *reinterpret_cast<v4d_view*>(&c.f[h + e][l]) = r[e];
                else *reinterpret_cast<v4d_view*>(rec + 8 * (l + e) + h) = r[e];
            }
        }
#endif
    for (; l < m; ++l)
        for (int k = 0; k < 8; ++k) {
            if constexpr (to_fields) c.f[k][l] = rec[8 * l + k];
            else rec[8 * l + k] = c.f[k][l];
        }
}

/// Loads grains G[0..m) into c.
inline void load_chunk(const Grain* G, int m, GrainChunk& c)
{
    move_chunk<true>(const_cast<double*>(reinterpret_cast<const double*>(G)), m, c);
}

/// Stores c back into grains G[0..m).
inline void store_chunk(Grain* G, int m, GrainChunk& c) { move_chunk<false>(reinterpret_cast<double*>(G), m, c); }

enum Field { f_sx, f_sy, f_vx, f_vy, f_w, f_a, f_inv_m, f_inv_I };

/// The kinetic stress terms m v v (xx, yy, xy) of chunk grains [0, m). Their sums are
/// always taken in grain order, per grain block (add_kinetic, or inside the grain pass's
/// own sum loop, where three more independent chains cost no extra latency).
struct KineticTerms {
    alignas(64) double xx[chunk], yy[chunk], xy[chunk];
};
inline void kinetic_terms(const GrainChunk& c, const double* mass, int m, KineticTerms& t)
{
    for (int l = 0; l < m; ++l) {
        const double vx = c.f[f_vx][l], vy = c.f[f_vy][l];
        t.xx[l] = mass[l] * vx * vx;
        t.yy[l] = mass[l] * vy * vy;
        t.xy[l] = mass[l] * vx * vy;
    }
}
/// Adds the terms of grains [0, m) in grain order to s[0..3).
inline void add_kinetic(const KineticTerms& t, int m, double* s)
{
    for (int l = 0; l < m; ++l) {
        s[0] += t.xx[l];
        s[1] += t.yy[l];
        s[2] += t.xy[l];
    }
}

/// The squared displacements since the list's build of chunk grains [0, m) at edges Lx, Ly;
/// returns the largest. A maximum does not depend on the order it is taken in (the squares
/// are never -0, and a NaN loses every comparison in any order), so 8 lanes take it.
inline double max_displacement2(const GrainChunk& c, const double* bx, const double* by, int m, double Lx, double Ly)
{
    constexpr int w = 8;
    alignas(64) double d2[chunk];
    for (int l = 0; l < m; ++l) {
        const double ux = (c.f[f_sx][l] - bx[l]) * Lx, uy = (c.f[f_sy][l] - by[l]) * Ly;
        d2[l] = ux * ux + uy * uy;
    }
    const int mw = (m + w - 1) / w * w;
    for (int l = m; l < mw; ++l) d2[l] = 0;
    alignas(64) double lane[w] = {};
    for (int l0 = 0; l0 < mw; l0 += w)
        for (int e = 0; e < w; ++e) lane[e] = lane[e] < d2[l0 + e] ? d2[l0 + e] : lane[e];
    double d = 0;
    for (int e = 0; e < w; ++e) d = d < lane[e] ? lane[e] : d;
    return d;
}

inline MotionArrays motion_of(GrainChunk& c) { return {c.f[f_sx], c.f[f_sy], c.f[f_vx], c.f[f_vy], c.f[f_w]}; }

/// Grains per incidence group (see NeighbourList::index in dem/neighbours.hpp).
constexpr int inc_lanes = 8;
static_assert(chunk % inc_lanes == 0, "chunks hold whole incidence groups");

/// Sums the incidence slots of group grp (grains inc_lanes grp + l): slot p of lane l is
/// base[grp] + inc_lanes p + l, unused slots hold +0. Each grain's slots are added in
/// their order from +0, so a padding +0 changes no bit (a sum from +0 is never -0).
inline void sum_group(const std::int32_t* base, std::size_t grp, const double* IX, const double* IY,
                      const double* IT, double* fx, double* fy, double* t)
{
    alignas(64) double sx[inc_lanes] = {}, sy[inc_lanes] = {}, st[inc_lanes] = {};
    for (std::int32_t q = base[grp]; q < base[grp + 1]; q += inc_lanes)
        for (int l = 0; l < inc_lanes; ++l) {
            sx[l] += IX[q + l];
            sy[l] += IY[q + l];
            st[l] += IT[q + l];
        }
    for (int l = 0; l < inc_lanes; ++l) fx[l] = sx[l], fy[l] = sy[l], t[l] = st[l];
}


/// Pairs per group of the pair loop: each lane keeps its own partial sums (fixed: part of the
/// summation order).
constexpr int lanes = 8;

/// The grain data of a group of pairs (k = 0..lanes), as the pair kernel reads it: the
/// differences j - i of reduced position and velocity, both radii and spins, the pair's
/// tangential spring and damping.
struct PairLanes {
    alignas(64) double dx[lanes], dy[lanes], dvx[lanes], dvy[lanes], ai[lanes], aj[lanes], wi[lanes], wj[lanes],
        ft[lanes], eta[lanes];
};

/// Scalar loads into the lane arrays; lanes m..lanes are padding: apart, no contact.
inline void gather_pairs_scalar(const Grain* G, const std::int32_t* PI, const std::int32_t* PJ, const double* FT,
                                const double* ETA, int m, PairLanes& L)
{
    for (int l = 0; l < m; ++l) {
        const Grain& gi = G[PI[l]];
        const Grain& gj = G[PJ[l]];
        L.dx[l] = gj.sx - gi.sx;
        L.dy[l] = gj.sy - gi.sy;
        L.dvx[l] = gj.vx - gi.vx;
        L.dvy[l] = gj.vy - gi.vy;
        L.ai[l] = gi.a;
        L.aj[l] = gj.a;
        L.wi[l] = gi.w;
        L.wj[l] = gj.w;
        L.ft[l] = FT[l];
        L.eta[l] = ETA[l];
    }
    for (int l = m; l < lanes; ++l) {
        L.dx[l] = L.dy[l] = 0.25;
        L.dvx[l] = L.dvy[l] = L.wi[l] = L.wj[l] = L.ft[l] = L.eta[l] = 0;
        L.ai[l] = L.aj[l] = 1e-6;
    }
}

#if GRAN_SHUFFLE_AVX512
/// A full group with AVX-512: 16 whole records transposed in registers (gather_fields).
inline void gather_pairs_avx512(const Grain* G, const std::int32_t* PI, const std::int32_t* PJ, const double* FT,
                                const double* ETA, PairLanes& L)
{
    static_assert(lanes == 8);
    v8d fi[6], fj[6];
    gather_fields(G, PI, fi);
    gather_fields(G, PJ, fj);
    const v8d d[4] = {fj[0] - fi[0], fj[1] - fi[1], fj[2] - fi[2], fj[3] - fi[3]};
    std::memcpy(L.dx, &d[0], sizeof(v8d));
    std::memcpy(L.dy, &d[1], sizeof(v8d));
    std::memcpy(L.dvx, &d[2], sizeof(v8d));
    std::memcpy(L.dvy, &d[3], sizeof(v8d));
    std::memcpy(L.wi, &fi[4], sizeof(v8d));
    std::memcpy(L.wj, &fj[4], sizeof(v8d));
    std::memcpy(L.ai, &fi[5], sizeof(v8d));
    std::memcpy(L.aj, &fj[5], sizeof(v8d));
    std::memcpy(L.ft, FT, sizeof(v8d));
    std::memcpy(L.eta, ETA, sizeof(v8d));
}
#endif

#if GRAN_SHUFFLE_AVX
/// Field f of the 4 grains p[0..3] in one register.
#define GRAN_FIELD4(p, f) (v4d{(p)[0]->f, (p)[1]->f, (p)[2]->f, (p)[3]->f})
/// A full group with AVX: each field of 4 grains built in a register from scalar loads (no
/// round trip through the stack, whose scalar stores the vector loads cannot forward from).
inline void gather_pairs_avx(const Grain* G, const std::int32_t* PI, const std::int32_t* PJ, const double* FT,
                             const double* ETA, PairLanes& L)
{
    for (int h = 0; h < lanes; h += 4) {
        const Grain* i[4] = {G + PI[h], G + PI[h + 1], G + PI[h + 2], G + PI[h + 3]};
        const Grain* j[4] = {G + PJ[h], G + PJ[h + 1], G + PJ[h + 2], G + PJ[h + 3]};
        const v4d dx4 = GRAN_FIELD4(j, sx) - GRAN_FIELD4(i, sx);
        const v4d dy4 = GRAN_FIELD4(j, sy) - GRAN_FIELD4(i, sy);
        const v4d dvx4 = GRAN_FIELD4(j, vx) - GRAN_FIELD4(i, vx);
        const v4d dvy4 = GRAN_FIELD4(j, vy) - GRAN_FIELD4(i, vy);
        const v4d ai4 = GRAN_FIELD4(i, a), aj4 = GRAN_FIELD4(j, a);
        const v4d wi4 = GRAN_FIELD4(i, w), wj4 = GRAN_FIELD4(j, w);
        std::memcpy(L.dx + h, &dx4, sizeof(v4d));
        std::memcpy(L.dy + h, &dy4, sizeof(v4d));
        std::memcpy(L.dvx + h, &dvx4, sizeof(v4d));
        std::memcpy(L.dvy + h, &dvy4, sizeof(v4d));
        std::memcpy(L.ai + h, &ai4, sizeof(v4d));
        std::memcpy(L.aj + h, &aj4, sizeof(v4d));
        std::memcpy(L.wi + h, &wi4, sizeof(v4d));
        std::memcpy(L.wj + h, &wj4, sizeof(v4d));
    }
    std::memcpy(L.ft, FT, sizeof L.ft);
    std::memcpy(L.eta, ETA, sizeof L.eta);
}
#undef GRAN_FIELD4
#endif

/// The contact flags of a full group (values 0..3 as doubles) stored as bytes: with
/// AVX-512 one vector conversion and one narrowing move (GCC had made it eight scalar
/// conversions and a chain of shifts, 3.8 % of a one-thread step at N = 10 000); the
/// conversion of a small integer is exact, so every body stores the same bytes.
inline void store_flags(const double* fl, std::uint8_t* out)
{
#if GRAN_SHUFFLE_AVX512
    typedef int v8si __attribute__((vector_size(32)));
    typedef unsigned char v8qu __attribute__((vector_size(8)));
    v8d f;
    std::memcpy(&f, fl, sizeof f);
    const v8qu b = __builtin_convertvector(__builtin_convertvector(f, v8si), v8qu);
    std::memcpy(out, &b, sizeof b);
#else
    for (int l = 0; l < lanes; ++l) out[l] = static_cast<std::uint8_t>(fl[l]);
#endif
}

/// The group of m <= lanes pairs (PI[l], PJ[l]), l < m, with their springs FT[l] and damping
/// ETA[l], gathered into L: a full group by this build's widest body, a partial one (the
/// last of a block) by the scalar body with padding lanes. The same bits from every body.
inline void gather_pairs(const Grain* G, const std::int32_t* PI, const std::int32_t* PJ, const double* FT,
                         const double* ETA, int m, PairLanes& L)
{
#if GRAN_SHUFFLE_AVX512
    if (m == lanes) return gather_pairs_avx512(G, PI, PJ, FT, ETA, L);
#elif GRAN_SHUFFLE_AVX
    if (m == lanes) return gather_pairs_avx(G, PI, PJ, FT, ETA, L);
#endif
    gather_pairs_scalar(G, PI, PJ, FT, ETA, m, L);
}


} // namespace layout
} // namespace gran::dem
