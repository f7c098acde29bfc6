#!/usr/bin/env python3
"""Writes docs/api.md from the portable headers, so the API reference cannot drift from the code.

Every public function, struct and constant in shaders_include/pdfsim/*.h (and the bridge
prototypes) is listed with the comment block written above it in the header. The hand-written
introduction lives in docs/api_intro.md. `--check` exits 1 when docs/api.md is stale (a ctest case
runs it).

Usage: scripts/gen_api_docs.py [--check]
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
HEADERS = ["platform.h", "math.h", "packing.h", "rng.h", "params.h", "reservoir.h", "vmf.h",
           "direction_estimator.h", "heuristics.h", "bridge.h", "initial_sampling.h",
           "temporal_resampling.h", "spatial_resampling.h", "stages.h", "core.h"]


def file_summary(lines):
    out = []
    for line in lines:
        if not line.startswith("//"):
            break
        out.append(line[2:].strip())
    return " ".join(x for x in out if x).strip()


def items(lines):
    """Yields (kind, signature, comment) for each public declaration."""
    i = 0
    n = len(lines)
    while i < n:
        line = lines[i]
        kind = None
        if line.startswith("PDFSIM_FUNC "):
            kind = "function"
        elif line.startswith("PDFSIM_CONST "):
            kind = "constant"
        elif line.startswith("struct "):
            kind = "struct"
        elif re.match(r"^(pdfsim_\w+|Pdfsim\w+) pdfsim_bridge_\w+\(", line):
            kind = "bridge"
        if kind is None:
            i += 1
            continue
        # comment block directly above
        j = i - 1
        comment = []
        while j >= 0 and lines[j].startswith("//"):
            comment.insert(0, lines[j][2:].strip())
            j -= 1
        if kind == "struct":
            body = [line]
            k = i + 1
            while k < n and not lines[k].startswith("};"):
                body.append(lines[k])
                k += 1
            body.append("};")
            sig = "\n".join(body)
            i = k + 1
        elif kind in ("function", "bridge"):
            sig_lines = [line]
            k = i
            while not sig_lines[-1].rstrip().endswith((")", ";", "{")) and k + 1 < n:
                k += 1
                if lines[k].strip() == "{":
                    break
                sig_lines.append(lines[k])
            sig = " ".join(s.strip() for s in sig_lines).rstrip(";").rstrip("{").strip()
            i = k + 1
        else:
            sig = line.strip()
            inline = ""
            if "//" in sig:
                sig, inline = sig.split("//", 1)
                sig = sig.strip()
                comment.append(inline.strip())
            i += 1
        yield kind, sig, " ".join(c for c in comment if c)


def render():
    out = [(ROOT / "docs" / "api_intro.md").read_text().rstrip(), ""]
    for name in HEADERS:
        path = ROOT / "shaders_include" / "pdfsim" / name
        lines = path.read_text().splitlines()
        out.append(f"## `pdfsim/{name}`")
        out.append("")
        summary = file_summary(lines)
        if summary:
            out.append(summary)
            out.append("")
        consts = []
        for kind, sig, comment in items(lines):
            if kind == "constant":
                m = re.match(r"PDFSIM_CONST (\w+) (\w+) = (.*);", sig)
                if m:
                    consts.append(f"| `{m.group(2)}` | `{m.group(3)}` | {comment} |")
                continue
            if consts:
                out += ["| constant | value | meaning |", "|---|---|---|"] + consts + [""]
                consts = []
            if kind == "struct":
                out.append("```c")
                out.append(sig)
                out.append("```")
            else:
                out.append(f"```c\n{sig.replace('PDFSIM_FUNC ', '')}\n```")
            if comment:
                out.append(comment)
            out.append("")
        if consts:
            out += ["| constant | value | meaning |", "|---|---|---|"] + consts + [""]
    out.append("## C++ only: `include/pdfsim/host.hpp`")
    out.append("")
    host = (ROOT / "include" / "pdfsim" / "host.hpp").read_text().splitlines()
    for idx, line in enumerate(host):
        if line.startswith("inline "):
            j = idx - 1
            comment = []
            while j >= 0 and host[j].startswith("//"):
                comment.insert(0, host[j][2:].strip())
                j -= 1
            out.append(f"```cpp\n{line.strip()}\n```")
            out.append(" ".join(comment))
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def main():
    text = render()
    target = ROOT / "docs" / "api.md"
    if "--check" in sys.argv:
        if not target.exists() or target.read_text() != text:
            print("docs/api.md is out of date: run scripts/gen_api_docs.py", file=sys.stderr)
            return 1
        print("docs/api.md is up to date")
        return 0
    target.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
