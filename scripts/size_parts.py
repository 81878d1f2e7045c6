#!/usr/bin/env python3
"""Where the page's WebAssembly goes: its code and data split into parts, each part's size raw
and compressed alone by brotli -q 11 (what a static host serves).

Reads the release build's wasm as the compiler links it (before wasm-bindgen and wasm-opt),
whose name section names every function; names are demangled by `c++filt -s rust` (binutils).
wasm-opt then shrinks the code but changes little of its brotli size, so the parts' figures
are a fair split of the served file's. Parts compressed alone sum to a few per cent more than
the whole compressed at once (shared strings), which the total line shows; the UI's share is
therefore measured as what its functions add to the whole compressed at once. The data section
is not split by who uses it: all of it (the page's words, the built-in models, tables) counts
outside the UI, so the UI's share is a lower bound (a reviewer put its own data at about 18 KB
brotli more).

Usage: scripts/size_parts.py WASM [SERVED_WASM_BROTLI OTHER_FILES_BROTLI]
  WASM: target/wasm32-unknown-unknown/wasm-release/app.wasm, as a release build leaves it;
  with the served wasm's and the page's other files' brotli sizes (bytes), it also prints what
  the whole page would weigh without its UI components.
"""

import re
import subprocess
import sys
from collections import defaultdict


def leb(b, i):
    r = s = 0
    while True:
        x = b[i]
        i += 1
        r |= (x & 0x7F) << s
        s += 7
        if x < 0x80:
            return r, i


def sections(wasm):
    i, out = 8, []
    while i < len(wasm):
        sid = wasm[i]
        size, i = leb(wasm, i + 1)
        out.append((sid, i, size))
        i += size
    return out


def function_imports(wasm, off):
    count, j = leb(wasm, off)
    functions = 0
    for _ in range(count):
        for _ in range(2):  # module and field names
            n, j = leb(wasm, j)
            j += n
        kind = wasm[j]
        j += 1
        if kind == 0:  # function: type index
            _, j = leb(wasm, j)
            functions += 1
        elif kind == 1:  # table: element type, limits
            j += 1
            flags, j = leb(wasm, j)
            _, j = leb(wasm, j)
            if flags & 1:
                _, j = leb(wasm, j)
        elif kind == 2:  # memory: limits
            flags, j = leb(wasm, j)
            _, j = leb(wasm, j)
            if flags & 1:
                _, j = leb(wasm, j)
        elif kind == 3:  # global: value type, mutability
            j += 2
        else:
            raise SystemExit(f"unknown import kind {kind}")
    return functions


def function_names(wasm, off, size):
    n, j = leb(wasm, off)
    if wasm[j : j + n] != b"name":
        return None
    j += n
    end, names = off + size, {}
    while j < end:
        sub = wasm[j]
        length, j = leb(wasm, j + 1)
        if sub == 1:
            count, k = leb(wasm, j)
            for _ in range(count):
                index, k = leb(wasm, k)
                n, k = leb(wasm, k)
                names[index] = wasm[k : k + n].decode("utf8", "replace")
                k += n
        j += length
    return names


def brotli(b):
    return len(subprocess.run(["brotli", "-cq", "11"], input=bytes(b), capture_output=True, check=True).stdout)


# The parts. A function is the UI's if its name mentions src/ui or is Yew's made for a type of
# ours (a component, a hook's state); else it belongs to the crate (and for ours, the module) its
# name begins with, so `plotters::…::<our backend>` is plotting and `<Vec<our type>>::drop` Rust's.
UI = "UI components (src/ui, and Yew's code made for them)"
OURS = {
    "solver": "solver (src/solver)",
    "draw": "drawing and chart data (src/draw)",
    "doc": "document and editor (src/doc)",
    "model": "model format and checks (src/model)",
    "share": "share links, QR codes, exports",
    "export": "share links, QR codes, exports",
}
CRATES = [
    ("Yew itself (and its maps)", {"yew", "implicit_clone", "indexmap", "hashbrown"}),
    ("plotting (plotters)", {"plotters", "plotters_backend"}),
    ("linear algebra (nalgebra, matrixmultiply)", {"nalgebra", "matrixmultiply", "num_complex", "simba"}),
    ("JSON (serde, serde_json)", {"serde_json", "serde_core", "serde", "itoa", "zmij", "ryu"}),
    ("compression (miniz_oxide, adler2), base64, QR (qrcodegen)", {"miniz_oxide", "adler2", "base64", "qrcodegen"}),
    ("browser bindings (wasm-bindgen, js-sys, web-sys, gloo)", {"wasm_bindgen", "wasm_bindgen_futures", "js_sys", "web_sys", "gloo_render"}),
]
RUNTIME = "Rust's core, alloc, std, compiler builtins, allocator"


def part_of(name):
    if "damperlab::ui::" in name or ("yew::" in name and "damperlab::" in name):
        return UI
    m = re.match(r"[<&*\[(\s]*(?:mut |const |dyn )?([a-z_][a-z_0-9]*)(?:::([a-z_][a-z_0-9]*))?", name)
    crate, module = (m.group(1), m.group(2)) if m else ("", None)
    if crate == "damperlab":
        return OURS.get(module, "other DamperLab code")
    return next((label for label, crates in CRATES if crate in crates), RUNTIME)


def main(args):
    path = args[0]
    wasm = open(path, "rb").read()
    secs = sections(wasm)
    imports = next((function_imports(wasm, off) for sid, off, _ in secs if sid == 2), 0)
    names = {}
    for sid, off, size in secs:
        if sid == 0:
            names = function_names(wasm, off, size) or names
    if not names:
        raise SystemExit(f"{path} has no name section (build it with trunk --release first)")
    bodies = []
    for sid, off, _ in secs:
        if sid == 10:
            count, j = leb(wasm, off)
            for _ in range(count):
                n, k = leb(wasm, j)
                bodies.append(wasm[k : k + n])
                j = k + n
    mangled = [names.get(imports + i, "?") for i in range(len(bodies))]
    demangled = subprocess.run(
        ["c++filt", "-s", "rust"], input="\n".join(mangled), capture_output=True, text=True, check=True
    ).stdout.split("\n")
    parts = defaultdict(bytearray)
    for body, raw, name in zip(bodies, mangled, demangled):
        name = re.sub(r"\[[0-9a-f]+\]", "", name)
        if raw.startswith("__wbindgen_describe") or "wasm_bindgen::describe::" in name:
            continue  # wasm-bindgen reads these and removes them
        parts[part_of(name)] += body
    data = bytearray()
    for sid, off, size in secs:
        if sid == 11:
            count, j = leb(wasm, off)
            for _ in range(count):
                flags, j = leb(wasm, j)
                if flags == 0:  # active segment of memory 0: i32.const offset, end
                    _, j = leb(wasm, j + 1)
                    j += 1
                elif flags == 2:
                    _, j = leb(wasm, j)
                    _, j = leb(wasm, j + 1)
                    j += 1
                n, j = leb(wasm, j)
                data += wasm[j : j + n]
                j += n
    text, tables = bytearray(), bytearray()
    for m in re.finditer(rb"[\x20-\x7e\n\x80-\xf4]{6,}|.", bytes(data), re.S):
        (text if len(m.group(0)) >= 6 else tables).extend(m.group(0))
    rows = sorted(((label, b) for label, b in parts.items()), key=lambda r: -len(r[1]))
    rows += [
        ("data: text-like runs (words, built-in models, names)", text),
        ("data: tables, vtables, constants", tables),
    ]
    print(f"{'part of the wasm (raw: before wasm-opt)':58} {'raw':>9} {'brotli':>9}")
    sum_raw = sum_br = 0
    for label, b in rows:
        br = brotli(b)
        sum_raw += len(b)
        sum_br += br
        print(f"{label:58} {len(b):9d} {br:9d}")
    whole = brotli(b"".join(bytes(b) for _, b in rows))
    print(f"{'sum of the parts (each compressed alone)':58} {sum_raw:9d} {sum_br:9d}")
    print(f"{'the same bytes compressed at once':58} {sum_raw:9d} {whole:9d}")
    without = brotli(b"".join(bytes(b) for label, b in rows if label != UI))
    share = 1 - without / whole
    print(f"{'the same without the UI components':58} {sum_raw - len(parts[UI]):9d} {without:9d}")
    print(f"the UI components' share of the compressed wasm: {100 * share:.1f} %")
    if len(args) > 2:
        served, rest = int(args[1]), int(args[2])
        print(
            f"the whole page without its UI components: {(served * (1 - share) + rest) / 1000:.1f} KB brotli "
            f"(the wasm {served * (1 - share) / 1000:.1f}, the other files {rest / 1000:.1f})"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
