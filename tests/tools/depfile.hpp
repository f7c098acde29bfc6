// tests/tools/depfile.hpp - the Make-syntax depfile both compiler drivers write for Ninja's DEPFILE
// (pdfsim_dxc.cpp, pdfsim_slangc.cpp): "<output>: <file> <file> ...", one file per line.
#pragma once

#include <climits>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace pdfsim_tools {

// Make's escaping for a depfile path: spaces, '#' and '$'.
inline std::string make_escape(const std::string& path)
{
    std::string out;
    for (char c : path)
    {
        if (c == ' ' || c == '#')
            out += '\\';
        if (c == '$')
            out += '$';
        out += c;
    }
    return out;
}

// The absolute, symlink-free path of an existing file; the path itself when it cannot be resolved.
inline std::string absolute_path(const std::string& path)
{
    char buf[PATH_MAX];
    return realpath(path.c_str(), buf) ? std::string(buf) : path;
}

// Writes `depfile` listing `files` as the dependencies of `output`; false when it cannot be written.
inline bool write_depfile(const std::string& depfile, const std::string& output, const std::vector<std::string>& files)
{
    std::ofstream d(depfile, std::ios::trunc);
    d << make_escape(output) << ":";
    for (const std::string& f : files)
        d << " \\\n  " << make_escape(f);
    d << "\n";
    return bool(d);
}

}  // namespace pdfsim_tools
