// tests/tools/pdfsim_slangc.cpp - a command-line front end to Slang's compiler library for the
// tests: the slangpy wheel ships libslang-compiler.so without slangc (scripts/install-deps.sh).
//
//   pdfsim_slangc [--depfile <file.d>] <slangc arguments>     compile, as slangc would
//   pdfsim_slangc --opsource-unknown <in.spv> <out.spv>         copy for an older spirv-val
//
// Compiling: the arguments go to ICompileRequest::processCommandLineArguments, the option parser
// of slangc itself, in slangc's command-line mode (setCommandLineCompilerMode), so `-o` is written
// by Slang: `-lang hlsl|slang -target spirv -profile spirv_1_3 -entry main -stage compute -I dir
// -D X -g -o out.spv source.hlsl`. --depfile writes the files Slang read (Make syntax).
// --opsource-unknown: Slang marks its SPIR-V with OpSource language 11 (Slang), which spirv-val
// releases before 2024 reject ("Invalid source language operand"); the copy says 0 (Unknown).
// The library is dlopen'ed from PDFSIM_SLANG_LIBRARY (environment) or else from the path compiled
// in (PDFSIM_SLANG_DEFAULT_LIBRARY). Exit status: 0 success, 1 compile error, 2 usage or setup.
// Test tooling only: the SDK itself needs no Slang.
#include "depfile.hpp"
#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "slang.h"

#ifndef PDFSIM_SLANG_DEFAULT_LIBRARY
#define PDFSIM_SLANG_DEFAULT_LIBRARY "libslang-compiler.so"
#endif

namespace {

const char* const k_install_hint =
    "run scripts/install-deps.sh (it fetches Slang's pinned wheel) or set PDFSIM_SLANG_LIBRARY";

// Rewrites the language operand of every OpSource (opcode 3) from 11 (Slang) to 0 (Unknown).
int opsource_unknown(const char* in_path, const char* out_path)
{
    std::ifstream in(in_path, std::ios::binary);
    if (!in)
    {
        std::fprintf(stderr, "pdfsim_slangc: cannot read %s\n", in_path);
        return 2;
    }
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < 20 || bytes.size() % 4 != 0)
    {
        std::fprintf(stderr, "pdfsim_slangc: %s is not a SPIR-V module\n", in_path);
        return 2;
    }
    std::vector<uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    if (words[0] != 0x07230203u)
    {
        std::fprintf(stderr, "pdfsim_slangc: %s: no SPIR-V magic number\n", in_path);
        return 2;
    }
    for (size_t i = 5; i < words.size();)
    {
        const uint32_t count = words[i] >> 16, opcode = words[i] & 0xffffu;
        if (count == 0 || i + count > words.size())
        {
            std::fprintf(stderr, "pdfsim_slangc: %s: bad instruction at word %zu\n", in_path, i);
            return 2;
        }
        if (opcode == 3 && count >= 3 && words[i + 1] == 11)
            words[i + 1] = 0;
        i += count;
    }
    std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(words.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out)
    {
        std::fprintf(stderr, "pdfsim_slangc: cannot write %s\n", out_path);
        return 2;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc >= 2 && std::strcmp(argv[1], "--opsource-unknown") == 0)
    {
        if (argc != 4)
        {
            std::fprintf(stderr, "usage: pdfsim_slangc --opsource-unknown <in.spv> <out.spv>\n");
            return 2;
        }
        return opsource_unknown(argv[2], argv[3]);
    }

    std::string depfile, output;
    std::vector<const char*> args;
    for (int i = 1; i < argc; ++i)
    {
        if (std::strcmp(argv[i], "--depfile") == 0)
        {
            if (i + 1 >= argc)
            {
                std::fprintf(stderr, "pdfsim_slangc: --depfile needs a value\n");
                return 2;
            }
            depfile = argv[++i];
            continue;
        }
        if (std::strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            output = argv[i + 1];
        args.push_back(argv[i]);
    }
    if (args.empty())
    {
        std::fprintf(stderr, "usage: pdfsim_slangc [--depfile <file.d>] <slangc arguments>\n");
        return 2;
    }
    if (!depfile.empty() && output.empty())
    {
        std::fprintf(stderr, "pdfsim_slangc: --depfile needs -o <output>\n");
        return 2;
    }

    const char* lib_env = std::getenv("PDFSIM_SLANG_LIBRARY");
    const std::string lib = (lib_env && *lib_env) ? lib_env : PDFSIM_SLANG_DEFAULT_LIBRARY;
    void* handle = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
    {
        std::fprintf(stderr, "pdfsim_slangc: cannot load Slang (%s): %s\npdfsim_slangc: %s\n",
                     lib.c_str(), dlerror(), k_install_hint);
        return 2;
    }
    using CreateGlobalSession = SlangResult (*)(SlangInt, slang::IGlobalSession**);
    auto create = reinterpret_cast<CreateGlobalSession>(dlsym(handle, "slang_createGlobalSession"));
    if (!create)
    {
        std::fprintf(stderr, "pdfsim_slangc: %s has no slang_createGlobalSession\npdfsim_slangc: %s\n",
                     lib.c_str(), k_install_hint);
        return 2;
    }

    slang::IGlobalSession* session = nullptr;
    if (SLANG_FAILED(create(SLANG_API_VERSION, &session)) || !session)
    {
        std::fprintf(stderr, "pdfsim_slangc: slang_createGlobalSession failed (%s)\n", lib.c_str());
        return 2;
    }
    slang::ICompileRequest* request = nullptr;
    // The compile-request API is marked deprecated, but it is the one that takes slangc's
    // command line; the newer session API has no equivalent of processCommandLineArguments.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
    const SlangResult created = session->createCompileRequest(&request);
#pragma GCC diagnostic pop
    if (SLANG_FAILED(created) || !request)
    {
        std::fprintf(stderr, "pdfsim_slangc: createCompileRequest failed\n");
        session->release();
        return 2;
    }
    request->setCommandLineCompilerMode();  // write -o outputs, as slangc does

    int status = 0;
    SlangResult r = request->processCommandLineArguments(args.data(), static_cast<int>(args.size()));
    if (SLANG_FAILED(r))
        status = 2;
    else if (SLANG_FAILED(request->compile()))
        status = 1;
    const char* diagnostics = request->getDiagnosticOutput();
    if (diagnostics && *diagnostics)
        std::fprintf(stderr, "%s", diagnostics);
    if (status != 0 && !output.empty())
        std::remove(output.c_str());

    if (status == 0 && !depfile.empty())
    {
        std::vector<std::string> files;
        for (int i = 0; i < request->getDependencyFileCount(); ++i)
            files.push_back(pdfsim_tools::absolute_path(request->getDependencyFilePath(i)));
        if (!pdfsim_tools::write_depfile(depfile, output, files))
        {
            std::fprintf(stderr, "pdfsim_slangc: cannot write %s\n", depfile.c_str());
            status = 2;
        }
    }
    request->release();
    session->release();
    return status;
}
