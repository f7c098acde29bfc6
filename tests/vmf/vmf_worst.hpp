// tests/vmf/vmf_worst.hpp - keeps the worst case of a sweep, so one assertion reports it.
#ifndef PDFSIM_TESTS_VMF_WORST_HPP
#define PDFSIM_TESTS_VMF_WORST_HPP

#include <cmath>
#include <cstdio>
#include <string>

namespace vmf_ref {

// The largest value seen (an error, or an error over its allowance) and where it was seen.
struct Worst
{
    double value = 0.0;
    std::string where = "(none)";
    long count = 0;
    void add(double v, const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0)
    {
        ++count;
        if (std::isnan(value)) return;  // a NaN already seen stays the worst
        if (std::isnan(v) || v > value)
        {
            value = v;
            char buf[256];
            std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
            where = buf;
        }
    }
};

}  // namespace vmf_ref

#endif  // PDFSIM_TESTS_VMF_WORST_HPP
