#include "dem/integrator.hpp"

#include "core/error.hpp"

namespace gran::dem {

namespace {

void permute_one(std::vector<double>& v, const std::vector<std::int32_t>& order, std::vector<double>& tmp)
{
    tmp.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
    v.swap(tmp);
}

void check_sizes(const Derivatives& d)
{
    const std::size_t n = d.ax.size();
    for (const auto* v : {&d.ay, &d.aw, &d.jx, &d.jy, &d.jw})
        if (v->size() != n) throw Failure("integrator state arrays differ in length");
}

} // namespace

void GearPC3::resize(std::size_t n)
{
    for (auto* v : {&m_ax, &m_ay, &m_aw, &m_jx, &m_jy, &m_jw}) v->assign(n, 0.0);
}

void GearPC3::restore(Derivatives&& d)
{
    check_sizes(d);
    m_ax = std::move(d.ax); m_ay = std::move(d.ay); m_aw = std::move(d.aw);
    m_jx = std::move(d.jx); m_jy = std::move(d.jy); m_jw = std::move(d.jw);
}

Derivatives GearPC3::save() const { return {m_ax, m_ay, m_aw, m_jx, m_jy, m_jw}; }

void GearPC3::permute(const std::vector<std::int32_t>& order)
{
    std::vector<double> tmp;
    for (auto* v : {&m_ax, &m_ay, &m_aw, &m_jx, &m_jy, &m_jw}) permute_one(*v, order, tmp);
}

void VelocityVerlet::resize(std::size_t n)
{
    for (auto* v : {&m_ax, &m_ay, &m_aw}) v->assign(n, 0.0);
}

void VelocityVerlet::restore(Derivatives&& d)
{
    check_sizes(d);
    m_ax = std::move(d.ax); m_ay = std::move(d.ay); m_aw = std::move(d.aw);
}

Derivatives VelocityVerlet::save() const
{
    const std::size_t n = m_ax.size();
    return {m_ax, m_ay, m_aw, std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
}

void VelocityVerlet::permute(const std::vector<std::int32_t>& order)
{
    std::vector<double> tmp;
    for (auto* v : {&m_ax, &m_ay, &m_aw}) permute_one(*v, order, tmp);
}

} // namespace gran::dem
