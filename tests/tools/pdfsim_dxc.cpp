// tests/tools/pdfsim_dxc.cpp - a command-line front end to Microsoft's DXC (libdxcompiler.so) for
// the tests: the library ships in a PyPI wheel without its dxc program (scripts/install-deps.sh).
//
//   pdfsim_dxc [--depfile <file.d>] <dxc arguments> -Fo <output> <source.hlsl>
//
// Every argument except --depfile and -Fo goes to IDxcCompiler3::Compile unchanged, so the
// flags are dxc's own (-T cs_6_0 -E main -spirv -fspv-target-env=vulkan1.1 -HV 2021 -I dir -D X
// -Wall -WX -Zi ...). The source is the one argument that is not an option or an option's value.
// --depfile writes the headers the include handler opened (Make syntax, for Ninja's DEPFILE).
// The library is dlopen'ed from PDFSIM_DXC_LIBRARY (environment) or else from the path compiled
// in (PDFSIM_DXC_DEFAULT_LIBRARY). Exit status: 0 compiled, 1 compile error, 2 usage or setup.
// Test tooling only: the SDK itself needs no DXC.
#include "depfile.hpp"
#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dxcapi.h"

#ifndef PDFSIM_DXC_DEFAULT_LIBRARY
#define PDFSIM_DXC_DEFAULT_LIBRARY "libdxcompiler.so"
#endif

namespace {

const char* const k_install_hint =
    "run scripts/install-deps.sh (it fetches DXC's pinned wheel) or set PDFSIM_DXC_LIBRARY";

std::wstring widen(const std::string& s)
{
    std::wstring w;
    std::mbstate_t state{};
    const char* p = s.c_str();
    size_t n = std::mbsrtowcs(nullptr, &p, 0, &state);
    if (n == static_cast<size_t>(-1))  // not valid in the locale: take the bytes as they are
        return std::wstring(s.begin(), s.end());
    w.resize(n);
    p = s.c_str();
    state = std::mbstate_t{};
    std::mbsrtowcs(&w[0], &p, n, &state);
    return w;
}

std::string narrow(const wchar_t* w)
{
    std::mbstate_t state{};
    const wchar_t* p = w;
    size_t n = std::wcsrtombs(nullptr, &p, 0, &state);
    if (n == static_cast<size_t>(-1))
        return std::string();
    std::string s(n, '\0');
    p = w;
    state = std::mbstate_t{};
    std::wcsrtombs(&s[0], &p, n, &state);
    return s;
}


// Wraps DXC's default include handler and records every file it opened.
struct RecordingIncludeHandler final : IDxcIncludeHandler
{
    IDxcIncludeHandler* inner = nullptr;
    std::set<std::string> files;
    ULONG refs = 1;

    HRESULT STDMETHODCALLTYPE LoadSource(LPCWSTR name, IDxcBlob** out) override
    {
        HRESULT hr = inner->LoadSource(name, out);
        if (SUCCEEDED(hr) && *out)
            files.insert(pdfsim_tools::absolute_path(narrow(name)));
        return hr;
    }
    HRESULT STDMETHODCALLTYPE QueryInterface(REFIID iid, void** out) override
    {
        if (IsEqualIID(iid, __uuidof(IDxcIncludeHandler)) || IsEqualIID(iid, __uuidof(IUnknown)))
        {
            *out = static_cast<IDxcIncludeHandler*>(this);
            AddRef();
            return S_OK;
        }
        *out = nullptr;
        return E_NOINTERFACE;
    }
    ULONG STDMETHODCALLTYPE AddRef() override { return ++refs; }
    ULONG STDMETHODCALLTYPE Release() override { return --refs; }  // lives on main()'s stack
};

template <class T> struct Ref
{
    T* p = nullptr;
    ~Ref()
    {
        if (p)
            p->Release();
    }
    T** operator&() { return &p; }
    T* operator->() const { return p; }
};

// Options of dxc that take a separate value (so that the value is not taken for the source).
bool takes_value(const std::string& a)
{
    static const char* const k[] = {"-T", "-E", "-I", "-D", "-HV", "-Fo", "-Fe", "-Fd", "-Fc",
        "-Fh", "-Fre", "-Frs", "-Fsh", "-Vn", "-setrootsignature", "-exports", "-fvk-bind-register",
        "-fvk-binding-shift", "-fvk-u-shift", "-fvk-t-shift", "-fvk-s-shift", "-fvk-b-shift",
        "--depfile"};
    for (const char* o : k)
        if (a == o)
            return true;
    return false;
}

}  // namespace

int main(int argc, char** argv)
{
    std::setlocale(LC_ALL, "");
    std::string output, depfile, source;
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i)
    {
        std::string a = argv[i];
        if ((a == "-Fo" || a == "--depfile") && i + 1 >= argc)
        {
            std::fprintf(stderr, "pdfsim_dxc: %s needs a value\n", a.c_str());
            return 2;
        }
        if (a == "-Fo")
        {
            output = argv[++i];
            continue;
        }
        if (a == "--depfile")
        {
            depfile = argv[++i];
            continue;
        }
        if (a == "--help" || a == "-h")
        {
            std::printf("usage: pdfsim_dxc [--depfile <file.d>] <dxc arguments> -Fo <out> <source>\n");
            return 0;
        }
        args.push_back(a);
        if (a[0] != '-')
        {
            if (!source.empty())
            {
                std::fprintf(stderr, "pdfsim_dxc: two sources: %s and %s\n", source.c_str(), a.c_str());
                return 2;
            }
            source = a;
        }
        else if (takes_value(a) && i + 1 < argc)
            args.push_back(argv[++i]);
    }
    if (source.empty() || output.empty())
    {
        std::fprintf(stderr, "pdfsim_dxc: need a source file and -Fo <output> (see --help)\n");
        return 2;
    }

    std::ifstream in(source, std::ios::binary);
    if (!in)
    {
        std::fprintf(stderr, "pdfsim_dxc: cannot read %s\n", source.c_str());
        return 2;
    }
    std::stringstream text;
    text << in.rdbuf();
    const std::string code = text.str();

    const char* lib_env = std::getenv("PDFSIM_DXC_LIBRARY");
    const std::string lib = (lib_env && *lib_env) ? lib_env : PDFSIM_DXC_DEFAULT_LIBRARY;
    void* handle = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
    {
        std::fprintf(stderr, "pdfsim_dxc: cannot load DXC (%s): %s\npdfsim_dxc: %s\n", lib.c_str(),
                     dlerror(), k_install_hint);
        return 2;
    }
    auto create = reinterpret_cast<DxcCreateInstanceProc>(dlsym(handle, "DxcCreateInstance"));
    if (!create)
    {
        std::fprintf(stderr, "pdfsim_dxc: %s has no DxcCreateInstance\npdfsim_dxc: %s\n", lib.c_str(),
                     k_install_hint);
        return 2;
    }

    int status = 2;
    {
        Ref<IDxcUtils> utils;
        Ref<IDxcCompiler3> compiler;
        RecordingIncludeHandler includes;
        if (FAILED(create(CLSID_DxcUtils, __uuidof(IDxcUtils), reinterpret_cast<void**>(&utils))) ||
            FAILED(create(CLSID_DxcCompiler, __uuidof(IDxcCompiler3), reinterpret_cast<void**>(&compiler))) ||
            FAILED(utils->CreateDefaultIncludeHandler(&includes.inner)))
        {
            std::fprintf(stderr, "pdfsim_dxc: DxcCreateInstance failed in %s\n", lib.c_str());
            return 2;
        }

        std::vector<std::wstring> wide;
        for (const std::string& a : args)
            wide.push_back(widen(a));
        std::vector<LPCWSTR> wargs;
        for (const std::wstring& w : wide)
            wargs.push_back(w.c_str());

        DxcBuffer buffer{code.data(), code.size(), DXC_CP_UTF8};
        Ref<IDxcResult> result;
        HRESULT hr = compiler->Compile(&buffer, wargs.data(), static_cast<UINT32>(wargs.size()),
                                       &includes, __uuidof(IDxcResult), reinterpret_cast<void**>(&result));
        if (FAILED(hr) || !result.p)
        {
            std::fprintf(stderr, "pdfsim_dxc: Compile() failed (0x%08x)\n", static_cast<unsigned>(hr));
            includes.inner->Release();
            return 2;
        }
        Ref<IDxcBlobUtf8> errors;
        if (result->HasOutput(DXC_OUT_ERRORS) &&
            SUCCEEDED(result->GetOutput(DXC_OUT_ERRORS, __uuidof(IDxcBlobUtf8),
                                        reinterpret_cast<void**>(&errors), nullptr)) &&
            errors.p && errors->GetStringLength() > 0)
        {
            // Without libdxil.so (not redistributed for Linux) every DXIL build says that the
            // container is unsigned; that is known and documented, so it is not repeated per
            // shader. Every other message is printed as DXC wrote it.
            std::string text(errors->GetStringPointer(), errors->GetStringLength());
            const std::string unsigned_note =
                "warning: DXIL signing library (dxil.dll,libdxil.so) not found.";
            size_t at = text.find(unsigned_note);
            if (at != std::string::npos)
            {
                size_t end = text.find('\n', at);
                end = end == std::string::npos ? text.size() : end + 1;
                while (end < text.size() && text[end] == '\n')
                    ++end;
                text.erase(at, end - at);
            }
            std::fprintf(stderr, "%s", text.c_str());
        }

        HRESULT compile_status = E_FAIL;
        result->GetStatus(&compile_status);
        Ref<IDxcBlob> object;
        if (SUCCEEDED(compile_status) &&
            SUCCEEDED(result->GetOutput(DXC_OUT_OBJECT, __uuidof(IDxcBlob),
                                        reinterpret_cast<void**>(&object), nullptr)) &&
            object.p && object->GetBufferSize() > 0)
        {
            std::ofstream out(output, std::ios::binary | std::ios::trunc);
            out.write(static_cast<const char*>(object->GetBufferPointer()),
                      static_cast<std::streamsize>(object->GetBufferSize()));
            status = out ? 0 : 2;
            if (!out)
                std::fprintf(stderr, "pdfsim_dxc: cannot write %s\n", output.c_str());
        }
        else
        {
            std::remove(output.c_str());
            status = 1;
        }

        if (status == 0 && !depfile.empty())
        {
            if (!pdfsim_tools::write_depfile(depfile, output, std::vector<std::string>(includes.files.begin(), includes.files.end())))
            {
                std::fprintf(stderr, "pdfsim_dxc: cannot write %s\n", depfile.c_str());
                status = 2;
            }
        }
        includes.inner->Release();
    }
    // The library is not dlclose'd: DXC's static destructors expect to run at process exit.
    return status;
}
