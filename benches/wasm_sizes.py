#!/usr/bin/env python3
"""What is big in a .wasm: function body sizes by name, grouped by crate.

    python3 benches/wasm_sizes.py FILE.wasm [TOP]

Needs a module with its "name" section (cargo's output before wasm-bindgen/wasm-opt).
Reads the WebAssembly binary format directly (code section 10, custom "name" section,
function-names subsection 1): no tool to install.
"""

import re
import sys
from collections import defaultdict


def leb(data, i):
    result, shift = 0, 0
    while True:
        b = data[i]
        i += 1
        result |= (b & 0x7F) << shift
        shift += 7
        if b < 0x80:
            return result, i


def sections(data):
    i = 8
    while i < len(data):
        sid = data[i]
        size, j = leb(data, i + 1)
        yield sid, data[j : j + size]
        i = j + size


def crate_of(name):
    """The crate of a Rust symbol (legacy `_ZN` or v0 `_R` mangling), else the name's start."""
    if name.startswith("_ZN"):
        rest = name[3:]
        m = re.match(r"(\d+)", rest)
        if m:
            seg = rest[len(m.group(1)) : len(m.group(1)) + int(m.group(1))]
            if seg.startswith("_$LT$"):  # <Type as Trait>::f: the type's crate
                seg = seg[5:].lstrip("&$RF")
                seg = re.sub(r"^(mut\$u20\$|\$u5b\$|\$LP\$)+", "", seg)
            return re.split(r"\.\.|\$", seg)[0] or "(impl)"
    if name.startswith("_R"):
        m = re.search(r"C[sy][0-9A-Za-z]*_(\d+)", name) or re.search(r"C(\d+)", name)
        if m:
            start = m.end()
            return name[start : start + int(m.group(1))]
    # Already demangled (wasm-bindgen does it): `<imucal::fit::X as T>::f`, `core[hash]::…`.
    m = re.match(r"[<&\s]*(?:mut\s+|dyn\s+|\[)*([A-Za-z_][A-Za-z0-9_]*)(?:\[[0-9a-f]+\])?::", name)
    if m:
        return m.group(1)
    if "shim" in name:  # an export's glue, with what wasm-opt inlined into it
        return "(export shims)"
    return "(" + re.split(r"[^A-Za-z0-9_]", name)[0][:30] + ")"


def main():
    data = open(sys.argv[1], "rb").read()
    top = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    imported_funcs, bodies, names = 0, [], {}
    custom = defaultdict(int)
    for sid, body in sections(data):
        if sid == 2:  # imports: count function imports, they come first in the index space
            n, i = leb(body, 0)
            for _ in range(n):
                for _ in range(2):
                    ln, i = leb(body, i)
                    i += ln
                kind = body[i]
                i += 1
                if kind == 0:
                    _, i = leb(body, i)
                    imported_funcs += 1
                elif kind == 1:
                    i += 1
                    flags, i = leb(body, i)
                    _, i = leb(body, i)
                    if flags & 1:
                        _, i = leb(body, i)
                elif kind == 2:
                    flags, i = leb(body, i)
                    _, i = leb(body, i)
                    if flags & 1:
                        _, i = leb(body, i)
                elif kind == 3:
                    i += 2
        elif sid == 10:
            n, i = leb(body, 0)
            for _ in range(n):
                size, j = leb(body, i)
                bodies.append(size + (j - i))
                i = j + size
        elif sid == 0:
            ln, i = leb(body, 0)
            name = body[i : i + ln].decode()
            custom[name] += len(body)
            if name == "name":
                i += ln
                while i < len(body):
                    sub = body[i]
                    size, j = leb(body, i + 1)
                    if sub == 1:
                        n, k = leb(body, j)
                        for _ in range(n):
                            idx, k = leb(body, k)
                            ln2, k = leb(body, k)
                            names[idx] = body[k : k + ln2].decode(errors="replace")
                            k += ln2
                    i = j + size
    total = sum(bodies)
    print(f"{sys.argv[1]}: {len(data)} bytes, code {total}, custom sections {dict(custom)}")
    rows = [(size, names.get(imported_funcs + k, f"func{k}")) for k, size in enumerate(bodies)]
    groups = defaultdict(int)
    for size, name in rows:
        groups[crate_of(name)] += size
    print("\nby crate (first path segment):")
    for g, size in sorted(groups.items(), key=lambda kv: -kv[1])[:20]:
        print(f"  {size:8d} {100 * size / total:5.1f}%  {g}")
    print(f"\nlargest {top} functions:")
    for size, name in sorted(rows, reverse=True)[:top]:
        print(f"  {size:8d}  {name[:150]}")


if __name__ == "__main__":
    main()
