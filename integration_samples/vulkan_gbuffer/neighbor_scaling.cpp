// neighbor_scaling.cpp - see neighbor_scaling.hpp.
#include "neighbor_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace vgb {
namespace {

double median_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n == 0 ? 0.0 : n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Line {
    bool ok = false;
    double a = 0.0, b = 0.0;  // y = a + b x
};

Line least_squares(const std::vector<double>& x, const std::vector<double>& y) {
    Line l;
    const size_t n = x.size();
    if (n < 2 || y.size() != n) return l;
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; ++i) {
        mx += x[i] / double(n);
        my += y[i] / double(n);
    }
    double sxx = 0.0, sxy = 0.0;
    for (size_t i = 0; i < n; ++i) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
    }
    if (!(sxx > 0.0)) return l;  // fewer than 2 distinct x
    l.ok = true;
    l.b = sxy / sxx;
    l.a = my - l.b * mx;
    return l;
}

// The two-sided 95 % quantile of Student's t with `df` degrees of freedom (a standard table; for a
// df between entries the next smaller df's value, which widens the interval slightly).
double t_quantile_975(size_t df) {
    static const struct { size_t df; double t; } table[] = {
        {1, 12.706}, {2, 4.303}, {3, 3.182}, {4, 2.776}, {5, 2.571}, {6, 2.447}, {7, 2.365}, {8, 2.306},
        {9, 2.262}, {10, 2.228}, {12, 2.179}, {15, 2.131}, {20, 2.086}, {25, 2.060}, {30, 2.042}, {40, 2.021},
        {60, 2.000}, {120, 1.980}};
    double t = 12.706;
    for (const auto& e : table)
        if (df >= e.df) t = e.t;
    return df > 1000 ? 1.960 : t;
}

}  // namespace

nlohmann::json neighbor_scaling_record(const std::vector<uint32_t>& neighbors, const std::vector<std::vector<double>>& ms) {
    nlohmann::json r;
    const size_t n = neighbors.size();
    r["rounds"] = ms.size();
    r["neighbors"] = neighbors;
    const std::vector<double> x(neighbors.begin(), neighbors.end());
    // Only complete rounds of positive values count (a timestamp of 0 ms would break the logs).
    std::vector<std::vector<double>> rounds;
    for (const auto& round : ms)
        if (round.size() == n && n > 0 && std::all_of(round.begin(), round.end(), [](double v) { return v > 0.0; }))
            rounds.push_back(round);
    nlohmann::json per_k = nlohmann::json::array(), med = nlohmann::json::array();
    for (size_t i = 0; i < n; ++i) {
        std::vector<double> v;
        for (const auto& round : ms)
            if (i < round.size()) v.push_back(round[i]);
        per_k.push_back(v);
        med.push_back(median_of(v));
    }
    r["ms"] = per_k;
    r["ms_median"] = med;
    for (const char* key : {"ms_profile", "intercept_ms", "per_neighbor_ms", "r2", "max_residual_ms",
                            "max_residual_fraction", "per_neighbor_fraction", "per_neighbor_fraction_ci95"})
        r[key] = nullptr;
    if (rounds.empty()) return r;

    // The within-round profile: log ms minus the round's level, per k the median over rounds.
    std::vector<double> level;
    for (const auto& round : rounds) {
        double m = 0.0;
        for (double v : round) m += std::log(v) / double(n);
        level.push_back(m);
    }
    const double level_median = median_of(level);
    std::vector<double> profile(n);
    for (size_t i = 0; i < n; ++i) {
        std::vector<double> d;
        for (size_t k = 0; k < rounds.size(); ++k) d.push_back(std::log(rounds[k][i]) - level[k]);
        profile[i] = std::exp(median_of(d) + level_median);
    }
    r["ms_profile"] = profile;

    const Line fit = least_squares(x, profile);
    if (!fit.ok) return r;
    r["intercept_ms"] = fit.a;
    r["per_neighbor_ms"] = fit.b;
    double mean = 0.0, ss_tot = 0.0, ss_res = 0.0, max_res = 0.0;
    for (double y : profile) mean += y / double(n);
    for (size_t i = 0; i < n; ++i) {
        const double e = profile[i] - (fit.a + fit.b * x[i]);
        ss_res += e * e;
        ss_tot += (profile[i] - mean) * (profile[i] - mean);
        max_res = std::max(max_res, std::fabs(e));
    }
    if (ss_tot > 0.0) r["r2"] = 1.0 - ss_res / ss_tot;
    r["max_residual_ms"] = max_res;
    const double rise = fit.b * (*std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end()));
    if (rise > 0.0) r["max_residual_fraction"] = max_res / rise;
    // Slope over intercept is free of the round's speed, so each round's own line gives one
    // estimate; their mean is the record's value and their spread its interval (Student's t).
    std::vector<double> f;
    for (const auto& round : rounds) {
        const Line l = least_squares(x, round);
        if (l.ok && l.a > 0.0) f.push_back(l.b / l.a);
    }
    if (!f.empty()) {
        double m = 0.0;
        for (double v : f) m += v / double(f.size());
        r["per_neighbor_fraction"] = m;
        if (f.size() >= 2) {
            double var = 0.0;
            for (double v : f) var += (v - m) * (v - m) / double(f.size() - 1);
            const double half = t_quantile_975(f.size() - 1) * std::sqrt(var / double(f.size()));
            r["per_neighbor_fraction_ci95"] = {m - half, m + half};
        }
    }
    return r;
}

}  // namespace vgb
