#!/usr/bin/env python3
"""The core's module graph: no import cycles, and folders used only in their order.

    python3 .ci/module-deps.py [crates/imucal/src] [-v]
    python3 .ci/module-deps.py --web [web] [-v]

Every `crate::…`, `super::…` and `child::…` path in the code (comments and doc comments
stripped, `use a::{b, c}` expanded, `crate::params!` macros skipped) is resolved to the
module that defines the item: a path through a folder's `mod.rs` that re-exports an item
(`pub use acc::AccCapture;`) counts as a use of the file that defines it. Edges are kept
per source file, production code apart from test code (a `#[cfg(test)]` item, or a
`tests.rs` included by `#[cfg(test)] mod tests;`, which counts as its parent's).

Fails (exit 1) on production code only:
  - a cycle between files (strongly connected components, Tarjan);
  - a cycle between the top-level folders;
  - a folder using one listed after it in ORDER (`lang`, `par` and `samples` are shared).
Test code is reported, not judged: its cycles and its uses of later folders (the seeded
generator and synthetic sessions of `simulate`) are listed as notes.

With --web, the page's modules instead: every `web/*.js` (comments stripped), its static
imports (`import … from './x.js'`, `export … from`) and dynamic ones (`import('./x.js')`)
of other page modules; a JSDoc type's `import('./x.js').T` is not an import, and the
generated modules under `pkg*/` are not the page's. Fails (exit 1) on:
  - an import cycle;
  - main.js, the composition root, imported by any module;
  - the store (state.js) importing, directly or not, a module that touches the DOM;
  - a file over MAX_LINES lines (split it by concern).
"""
import os
import re
import sys
from collections import defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
ARG = next((a for a in sys.argv[1:] if not a.startswith("-")), None)
ROOT = ARG or os.path.join(HERE, "..", "crates", "imucal", "src")
WEB_ROOT = ARG or os.path.join(HERE, "..", "web")
ORDER = ["lang", "par", "samples", "mavlink", "io", "capture", "fit", "px4", "ardupilot", "attitude", "noise", "inflight", "simulate", "experiment", "exercise"]
SHARED = {"lang", "par", "samples"}


def sccs(graph, nodes):
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(comp)

    sys.setrecursionlimit(10000)
    for v in nodes:
        if v not in index:
            visit(v)
    return out


ROOT_MODULE = "main.js"
STORE = "state.js"
MAX_LINES = 400
DOM = re.compile(r"\b(document|window|HTMLElement|requestAnimationFrame|localStorage)\b")
STATIC = re.compile(r"^\s*(?:import|export)\b[^;]*?\bfrom\s*['\"]\./([\w.-]+\.js)['\"]", re.M | re.S)
BARE = re.compile(r"^\s*import\s*['\"]\./([\w.-]+\.js)['\"]", re.M)
DYNAMIC = re.compile(r"\bimport\(\s*['\"]\./([\w.-]+\.js)['\"]\s*\)")


def strip_js_comments(text):
    """Drops /* … */ and // … comments, leaving strings (and so import specifiers) alone."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c in "'\"`":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(text[i : j + 1])
            i = j + 1
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def check_web(root):
    """The page's module graph (see the module docs, --web); returns the exit status."""
    files = sorted(f for f in os.listdir(root) if f.endswith(".js"))
    code, lines, edges = {}, {}, {}
    for f in files:
        with open(os.path.join(root, f), encoding="utf-8") as fh:
            text = fh.read()
        lines[f] = text.count("\n") + (0 if text.endswith("\n") else 1)
        code[f] = strip_js_comments(text)
        found = STATIC.findall(code[f]) + BARE.findall(code[f]) + DYNAMIC.findall(code[f])
        edges[f] = sorted({m for m in found if m in files and m != f})
    problems = ["import cycle: " + " ↔ ".join(sorted(c)) for c in sccs(edges, files)]
    importers = sorted(f for f in files if ROOT_MODULE in edges[f])
    if importers:
        problems.append(f"{ROOT_MODULE} is the composition root, yet imported by: {', '.join(importers)}")
    if STORE in files:
        seen, todo = set(), list(edges[STORE])
        while todo:
            m = todo.pop()
            if m not in seen:
                seen.add(m)
                todo.extend(edges[m])
        if DOM.search(code[STORE]):
            problems.append(f"{STORE}, the store, touches the DOM itself")
        dom = sorted(m for m in seen if DOM.search(code[m]))
        if dom:
            problems.append(f"{STORE}, the store, imports modules that touch the DOM: {', '.join(dom)}")
    problems += [f"{f}: {lines[f]} lines (at most {MAX_LINES}: split it by concern)" for f in files if lines[f] > MAX_LINES]
    if "-v" in sys.argv:
        for f in files:
            print(f"{f} ({lines[f]}) → {', '.join(edges[f]) or '–'}")
    for p in problems:
        print(f"web/: {p}", file=sys.stderr)
    if not problems:
        print(f"web/: {len(files)} modules, no import cycle, {ROOT_MODULE} imported by none, {STORE} free of the DOM, none over {MAX_LINES} lines")
    return 1 if problems else 0


if "--web" in sys.argv:
    sys.exit(check_web(WEB_ROOT))



def module_of(path):
    rel = os.path.relpath(path, ROOT)[:-3].split(os.sep)
    if rel[-1] in ("mod", "lib"):
        rel = rel[:-1]
    return tuple(rel)


files = {}
for d, _, fs in os.walk(ROOT):
    for f in fs:
        if f.endswith(".rs"):
            p = os.path.join(d, f)
            files[module_of(p)] = p
modules = set(files)
reexports = {}


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    out = []
    for line in text.split("\n"):
        # crude: drop `//` comments not inside a string
        i, in_str = 0, False
        while i < len(line):
            c = line[i]
            if c == '"' and (i == 0 or line[i - 1] != "\\"):
                in_str = not in_str
            if not in_str and line.startswith("//", i):
                line = line[:i]
                break
            i += 1
        out.append(line)
    return "\n".join(out)


def split_test(text):
    """(production, test) text: a `#[cfg(test)]` item runs to its closing brace."""
    prod, test = [], []
    i = 0
    while True:
        j = text.find("#[cfg(test)]", i)
        if j < 0:
            prod.append(text[i:])
            break
        prod.append(text[i:j])
        k = j + len("#[cfg(test)]")
        semi, brace = text.find(";", k), text.find("{", k)
        if brace < 0 or (0 <= semi < brace):
            test.append(text[j:semi + 1])
            i = semi + 1
            continue
        depth, m = 0, brace
        while m < len(text):
            if text[m] == "{":
                depth += 1
            elif text[m] == "}":
                depth -= 1
                if depth == 0:
                    break
            m += 1
        test.append(text[j:m + 1])
        i = m + 1
    return "\n".join(prod), "\n".join(test)


def expand_uses(text):
    """`use a::{b, c::{d}}` → the full paths `a::b`, `a::c::d`; other paths as they are."""
    paths = []

    def expand(prefix, body):
        depth, cur, parts = 0, "", []
        for c in body:
            if c == "{":
                depth += 1
            elif c == "}":
                depth -= 1
            if c == "," and depth == 0:
                parts.append(cur)
                cur = ""
            else:
                cur += c
        parts.append(cur)
        for part in parts:
            part = part.strip()
            if not part:
                continue
            m = re.match(r"^([\w:]*?)::\{(.*)\}$", part, re.S)
            if m:
                expand(prefix + m.group(1) + "::", m.group(2))
            else:
                paths.append(prefix + part.split(" as ")[0].strip())

    for m in re.finditer(r"\buse\s+((?:crate|super|self|\w+)(?:::\w+)*)::\{", text):
        start = m.end()
        depth, k = 1, start
        while depth:
            if text[k] == "{":
                depth += 1
            elif text[k] == "}":
                depth -= 1
            k += 1
        expand(m.group(1) + "::", text[start:k - 1])
    for m in re.finditer(r"\b((?:crate|super)(?:::\w+)+)(::\{|!)?", text):
        # `crate::params!` is a macro, not a module; `a::{…}` was expanded above
        if not m.group(2):
            paths.append(m.group(1))
    return paths


def resolve(current, path):
    segs = path.split("::")
    if segs[0] == "crate":
        base, rest = (), segs[1:]
    else:
        # `super` from a file module's own scope is its parent; from inline `mod tests`
        # inside it, `super` is the file module itself (handled by the caller).
        base = current
        rest = segs
        while rest and rest[0] == "super":
            base = base[:-1]
            rest = rest[1:]
    best = None
    for n in range(len(rest), -1, -1):
        cand = base + tuple(rest[:n])
        if cand in modules:
            best = cand
            break
    if best is None:
        return None
    seen = set()
    while n < len(rest) and (best, rest[n]) in reexports and (best, rest[n]) not in seen:
        seen.add((best, rest[n]))
        best = reexports[(best, rest[n])]
    return best


def edges_of(mod, text, test_part):
    out = set()
    # a bare `child::…` path (a `mod.rs` re-exporting or calling its own submodule)
    for m in re.finditer(r"(?<![:\w])(\w+)::", text):
        if mod + (m.group(1),) in modules:
            out.add(mod + (m.group(1),))
    for path in expand_uses(text):
        if path.startswith("super"):
            # inside an inline `mod tests {}` the first `super` is the file module itself
            if test_part and not files[mod].endswith("tests.rs"):
                path = path.replace("super", "self", 1)
                path = "::".join(["crate", *mod, *path.split("::")[1:]])
        target = resolve(mod, path)
        if target is not None and target != mod and target != ():
            out.add(target)
    return out


# `pub use child::Item;` in a module: `module::Item` is defined (or re-exported again) in
# `child`, so a path through the facade depends on `child`, not on the facade.
for mod, path in sorted(files.items()):
    text = split_test(strip_comments(open(path, encoding="utf-8").read()))[0]
    for m in re.finditer(r"\bpub(?:\([\w ]+\))?\s+use\s+([^;]+);", text):
        body = m.group(1).strip()
        for full in expand_uses("use " + body + ";") if "{" in body else [body]:
            full = full.split(" as ")[0].strip()
            segs = full.split("::")
            if segs[0] in ("crate", "super", "self"):
                if segs[0] == "self":
                    segs = ["crate", *mod, *segs[1:]]
                target = resolve(mod, "::".join(segs))
            else:
                target = resolve(mod, "::".join(["crate", *mod, *segs]))
            item = segs[-1]
            if target is not None and target != mod and item != "*":
                reexports[(mod, item)] = target

prod_edges, test_edges = defaultdict(set), defaultdict(set)
for mod, path in sorted(files.items()):
    text = strip_comments(open(path, encoding="utf-8").read())
    if mod and mod[-1] == "tests":
        # a `tests.rs` file is its parent's test code
        test_edges[mod[:-1]] |= edges_of(mod, text, False) - {mod[:-1]}
        continue
    p, t = split_test(text)
    prod_edges[mod] |= edges_of(mod, p, False)
    test_edges[mod] |= edges_of(mod, t, True) - {mod}


def name(m):
    return "::".join(m) or "crate"


def top(m):
    return m[0] if m else ""


status = 0
for label, graph in [("production", prod_edges),
                     ("production + tests", {m: prod_edges[m] | test_edges[m] for m in files})]:
    cyc = sccs(graph, sorted(m for m in files if not (m and m[-1] == "tests")))
    print(f"file-level cycles, {label}: {len(cyc)}")
    for c in cyc:
        print("   ", " ↔ ".join(sorted(name(m) for m in c)))
        if label == "production":
            status = 1

folder = defaultdict(set)
for m, ts in prod_edges.items():
    for t in ts:
        if top(m) != top(t):
            folder[top(m)].add(top(t))
cyc = sccs(folder, sorted(folder))
print(f"folder-level cycles, production: {len(cyc)}")
for c in cyc:
    print("   ", " ↔ ".join(sorted(c)))
    status = 1

violations = []
for label, graph in [("production", prod_edges), ("tests", test_edges)]:
    for m, ts in sorted(graph.items()):
        for t in sorted(ts):
            a, b = top(m), top(t)
            if a == b or b in SHARED or a not in ORDER or b not in ORDER:
                continue
            if ORDER.index(b) > ORDER.index(a):
                violations.append((label, name(m), name(t)))
print("uses of a folder listed later (tests: notes only):")
for label, a, b in violations:
    print(f"    [{label}] {a} → {b}")
    if label == "production":
        status = 1
if "-v" in sys.argv:
    print("folder edges:")
    for a in ORDER:
        print(f"    {a} → {', '.join(sorted(folder.get(a, ())))}")
sys.exit(status)
