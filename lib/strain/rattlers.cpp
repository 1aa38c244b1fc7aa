#include "strain/rattlers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace gran::strain {

std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts(const std::vector<double>& x,
                                                              const std::vector<double>& y,
                                                              const std::vector<double>& r, const Box& box)
{
    const std::size_t n = x.size();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    if (n < 2) return out;
    const double lx = box.lx(), ly = box.ly();
    const double rmax = *std::max_element(r.begin(), r.end());
    const double cutoff = 2 * rmax;  // no two disks farther apart than this touch
    if (!(lx > 2 * cutoff && ly > 2 * cutoff))
        throw Failure("the cell is narrower than two grain diameters: cannot find the contacts");
    // Cells at least cutoff wide, and at least 3 per side so that the 3 x 3
    // neighbourhood of a cell holds 9 distinct cells (each pair is seen once).
    const int ncx = std::max(3, static_cast<int>(std::floor(lx / cutoff)));
    const int ncy = std::max(3, static_cast<int>(std::floor(ly / cutoff)));
    const bool brute = lx / ncx < cutoff || ly / ncy < cutoff;  // a cell of fewer than 3 cutoffs
    auto touching = [&](std::size_t i, std::size_t j) {
        const Vec2 d = box.minimum_image({x[j] - x[i], y[j] - y[i]});
        const double s = r[i] + r[j];
        return norm2(d) < s * s;  // delta = r_i + r_j − |r_ij| > 0
    };
    if (brute) {
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j)
                if (touching(i, j)) out.emplace_back(std::uint32_t(i), std::uint32_t(j));
        return out;
    }
    auto cell_of = [](double v, double lo, double l, int nc) {
        int c = static_cast<int>(std::floor((v - lo) / l * nc));
        c %= nc;
        return c < 0 ? c + nc : c;
    };
    const std::size_t ncells = std::size_t(ncx) * std::size_t(ncy);
    // Counting sort of the grains by cell: start[c] .. start[c + 1] in member.
    std::vector<std::size_t> cell(n), start(ncells + 1, 0), member(n);
    for (std::size_t i = 0; i < n; ++i) {
        cell[i] = std::size_t(cell_of(y[i], box.ylo, ly, ncy)) * ncx + std::size_t(cell_of(x[i], box.xlo, lx, ncx));
        ++start[cell[i] + 1];
    }
    for (std::size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) member[fill[cell[i]]++] = i;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const int cx = int(cell[i] % ncx), cy = int(cell[i] / ncx);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const std::size_t c = std::size_t((cy + dy + ncy) % ncy) * ncx + std::size_t((cx + dx + ncx) % ncx);
                for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
                    const std::size_t j = member[k];
                    if (j > i && touching(i, j)) out.emplace_back(std::uint32_t(i), std::uint32_t(j));
                }
            }
    }
    std::sort(out.begin(), out.end());
    return out;
}

Rattlers find_rattlers(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                       const Box& box, int min_contacts)
{
    const std::size_t n = x.size();
    const auto pairs = contacts(x, y, r, box);
    // Adjacency in compressed rows.
    std::vector<std::size_t> start(n + 1, 0), nb(2 * pairs.size());
    for (const auto& [i, j] : pairs) {
        ++start[i + 1];
        ++start[j + 1];
    }
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (const auto& [i, j] : pairs) {
            nb[fill[i]++] = j;
            nb[fill[j]++] = i;
        }
    }
    Rattlers out;
    out.pairs = pairs.size();
    out.rattler.assign(n, 0);
    out.contacts.resize(n);
    std::vector<std::size_t> pending;
    for (std::size_t i = 0; i < n; ++i) {
        out.contacts[i] = int(start[i + 1] - start[i]);
        if (out.contacts[i] < min_contacts) {
            out.rattler[i] = 1;
            pending.push_back(i);
        }
    }
    // Removing a rattler lowers its neighbours' counts; any that falls below the
    // threshold is removed in turn. Each grain is removed once: O(N + contacts).
    while (!pending.empty()) {
        const std::size_t i = pending.back();
        pending.pop_back();
        for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
            const std::size_t j = nb[k];
            if (out.rattler[j]) continue;
            if (--out.contacts[j] < min_contacts) {
                out.rattler[j] = 1;
                pending.push_back(j);
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i)
        if (out.rattler[i]) {
            out.contacts[i] = 0;
            ++out.count;
        }
    return out;
}

RattlerChoice parse_rattler_choice(const std::string& text)
{
    if (text == "keep") return RattlerChoice::keep;
    if (text == "drop-triangles") return RattlerChoice::drop_triangles;
    if (text == "drop-grains") return RattlerChoice::drop_grains;
    throw UsageError("--rattlers must be keep, drop-triangles or drop-grains (got '" + text + "')");
}

std::string to_string(RattlerChoice choice)
{
    switch (choice) {
    case RattlerChoice::keep: return "keep";
    case RattlerChoice::drop_triangles: return "drop-triangles";
    case RattlerChoice::drop_grains: return "drop-grains";
    }
    return "keep";
}

std::string describe(const RattlerReport& report, RattlerChoice choice, int min_contacts)
{
    char percent[32];
    std::snprintf(percent, sizeof percent, "%.1f",
                  report.grains ? 100.0 * double(report.rattlers) / double(report.grains) : 0.0);
    std::string s = "rattlers: " + std::to_string(report.rattlers) + " of " + std::to_string(report.grains) +
                    " grains (" + percent + " %) with fewer than " + std::to_string(min_contacts) + " contacts; ";
    if (choice == RattlerChoice::drop_triangles)
        s += std::to_string(report.dropped) + " of " + std::to_string(report.triangles) + " triangles dropped";
    else
        s += std::to_string(report.triangles) + " triangles without them";
    return s;
}

TriangleField triangulate_gradients(const DisplacementField& d, RattlerChoice choice, int min_contacts,
                                    bool with_vertices, RattlerReport* report)
{
    if (choice == RattlerChoice::keep) {
        TriangleField f = triangulate_gradients(d, with_vertices);
        if (report) *report = {d.size(), 0, f.size(), 0};
        return f;
    }
    if (!d.has_radius)
        throw Failure("the rattlers' contacts need the grain radii: the displacement table has no column r");
    const Rattlers rat = find_rattlers(d.x, d.y, d.r, d.box, min_contacts);
    RattlerReport rep;
    rep.grains = d.size();
    rep.rattlers = rat.count;
    TriangleField f;
    if (choice == RattlerChoice::drop_grains) {
        if (rat.count == d.size()) throw Failure("every grain is a rattler: nothing to triangulate");
        DisplacementField kept;
        kept.box = d.box;
        kept.box2 = d.box2;
        kept.has_radius = d.has_radius;
        for (std::size_t i = 0; i < d.size(); ++i) {
            if (rat.rattler[i]) continue;
            kept.id.push_back(d.id[i]);
            kept.x.push_back(d.x[i]);
            kept.y.push_back(d.y[i]);
            kept.u.push_back(d.u[i]);
            kept.v.push_back(d.v[i]);
            kept.r.push_back(d.r[i]);
        }
        f = triangulate_gradients(kept, with_vertices);
        rep.triangles = f.size();
    } else {
        auto tris = periodic_delaunay(d.x, d.y, d.box, &d.id);
        rep.triangles = tris.size();
        const auto touches = [&](const PeriodicTriangle& t) {
            return rat.rattler[t.v[0]] || rat.rattler[t.v[1]] || rat.rattler[t.v[2]];
        };
        tris.erase(std::remove_if(tris.begin(), tris.end(), touches), tris.end());
        rep.dropped = rep.triangles - tris.size();
        if (tris.empty()) throw Failure("every triangle touches a rattler: no triangle left");
        f = triangle_gradients(d, tris, with_vertices);
    }
    f.rattlers = TriangleField::RattlerNote{to_string(choice), min_contacts, rat.count, d.size()};
    if (report) *report = rep;
    return f;
}

} // namespace gran::strain
