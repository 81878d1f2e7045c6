// Shortens the names of the functions the page's WebAssembly imports from its wasm-bindgen glue.
// wasm-bindgen names each import after the JS it calls plus a 16-digit hash
// (`__wbg_lastChild_d03af7c29f69e2ad`), and the name is written twice: in the module's import
// section and as a key of the glue's import object. The hashes do not compress, so the 230
// names cost about 5.7 KB brotli; short ones (`a`, `b`, … `aa`) cost almost nothing.
//
// Only the import section is rewritten: every other byte of the module is copied as it is
// (binaryen, which could rename them, re-encodes the whole module and adds 1 KB brotli).
// The same goes for the module's exports of wasm-bindgen's closure shims
// (`wasm_bindgen_<hash>___convert__closures_____invoke___…`, each over a hundred characters
// with the crate's hash), which the glue calls as `wasm.<name>`: they become `_a`, `_b`, …
// Every other export (`main`, `analyse_model`, which the analysis worker calls) keeps its name.
// A name the glue does not hold exactly once as an object key is an error, never a guess;
// and a module whose imports and glue disagree cannot be instantiated at all, so the browser
// tests would fail on the first load rather than on some later call.

const IMPORT_SECTION = 2;
const EXPORT_SECTION = 7;
/// wasm-bindgen's closure shims, the exports renamed.
const CLOSURE_SHIM = /^wasm_bindgen_[0-9a-f]+___convert__closures_/;

function readU32(bytes, at) {
  let value = 0, shift = 0, byte;
  do {
    if (at >= bytes.length) throw new Error("short-imports: truncated LEB128 number");
    byte = bytes[at++];
    value += (byte & 0x7f) * 2 ** shift;
    shift += 7;
  } while (byte & 0x80);
  return [value, at];
}

function u32(value) {
  const out = [];
  do {
    let byte = value & 0x7f;
    value = Math.floor(value / 128);
    if (value) byte |= 0x80;
    out.push(byte);
  } while (value);
  return out;
}

/// The n-th short name: a … z, A … Z, then two letters, and so on (valid JS property names).
export function shortName(n) {
  const letters = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  let name = "";
  for (n += 1; n > 0; n = Math.floor((n - 1) / letters.length)) {
    name = letters[(n - 1) % letters.length] + name;
  }
  return name;
}

/// Skips one import's description after its kind byte; returns the offset after it.
function skipDescription(body, at, kind) {
  const limits = (p) => {
    let flags, skip;
    [flags, p] = readU32(body, p);
    [skip, p] = readU32(body, p);
    if (flags & 1) [skip, p] = readU32(body, p);
    return p;
  };
  switch (kind) {
    case 0: return readU32(body, at)[1];        // function: its type index
    case 1: return limits(at + 1);              // table: element type, limits
    case 2: return limits(at);                  // memory: limits
    case 3: return at + 2;                      // global: value type, mutability
    case 4: return readU32(body, at + 1)[1];    // tag: attribute, type index
    default: throw new Error(`short-imports: unknown import kind ${kind}`);
  }
}

/// A section of entries rewritten: `entry(p)` reads the entry at offset `p` of `body` and
/// returns the pieces to write for it and the offset after it; the section's own header
/// (id, size, count) is written anew.
function rebuild(id, body, what, entry) {
  let [count, p] = readU32(body, 0);
  const section = [u32(count)];
  for (let k = 0; k < count; k++) {
    const [pieces, after] = entry(p);
    section.push(...pieces);
    p = after;
  }
  if (p !== body.length) throw new Error(`short-imports: the ${what} section has bytes after its ${what}s`);
  const parts = section.map((s) => Uint8Array.from(s));
  const length = parts.reduce((n, s) => n + s.length, 0);
  return [Uint8Array.of(id, ...u32(length)), ...parts];
}

/// Renames the module's function imports and its closure-shim exports: returns the new module
/// and the maps old → new name of each.
export function shortenImports(wasm) {
  const bytes = new Uint8Array(wasm);
  const out = [bytes.subarray(0, 8)];
  const names = new Map(), exports = new Map();
  const decoder = new TextDecoder(), encoder = new TextEncoder();
  let at = 8;
  while (at < bytes.length) {
    const id = bytes[at];
    const [size, start] = readU32(bytes, at + 1);
    const end = start + size;
    const body = bytes.subarray(start, end);
    if (id === EXPORT_SECTION) {
      out.push(...rebuild(id, body, "export", (p) => {
        let len;
        [len, p] = readU32(body, p);
        const field = decoder.decode(body.subarray(p, p + len));
        p += len;
        const after = readU32(body, p + 1)[1];   // kind byte, then the item's index
        let name = field;
        if (body[p] === 0 && CLOSURE_SHIM.test(field)) {
          name = `_${shortName(exports.size)}`;
          exports.set(field, name);
        }
        const encoded = encoder.encode(name);
        return [[u32(encoded.length), encoded, body.subarray(p, after)], after];
      }));
    } else if (id === IMPORT_SECTION) {
      out.push(...rebuild(id, body, "import", (p) => {
        let len;
        [len, p] = readU32(body, p);
        const module = body.subarray(p, p + len);
        p += len;
        [len, p] = readU32(body, p);
        const field = decoder.decode(body.subarray(p, p + len));
        p += len;
        const kind = body[p];
        const after = skipDescription(body, p + 1, kind);
        let name = field;
        if (kind === 0) {
          if (names.has(field)) throw new Error(`short-imports: ${field} is imported twice`);
          name = shortName(names.size);
          names.set(field, name);
        }
        const encoded = encoder.encode(name);
        return [[u32(module.length), module, u32(encoded.length), encoded, body.subarray(p, after)], after];
      }));
    } else {
      out.push(bytes.subarray(at, end));
    }
    at = end;
  }
  return { wasm: Buffer.concat(out), names, exports };
}

/// The glue with each import object key renamed; throws when a name is not exactly one key.
export function renameKeys(glue, names) {
  let renamed = glue;
  for (const [from, to] of names) {
    const escaped = from.replace(/\$/g, "\\$");
    const found = renamed.match(new RegExp(`\\b${escaped}\\b`, "g")) || [];
    const asKey = new RegExp(`\\b${escaped}\\s*:`);
    if (found.length !== 1 || !asKey.test(renamed)) {
      throw new Error(`short-imports: the glue holds ${from} ${found.length} times, not once as a key`);
    }
    renamed = renamed.replace(asKey, `${to}:`);
  }
  return renamed;
}

/// The glue with each renamed export's calls (`wasm.<name>`) renamed; throws when there is
/// none, or when the name is also written as a string (`wasm["<name>"]`), which would keep the
/// old name. (The glue also names its own JS wrapper of each shim so; that is a local name,
/// which terser shortens anyway, and is left as it is.)
export function renameUses(glue, exports) {
  let renamed = glue;
  for (const [from, to] of exports) {
    const asProperty = new RegExp(`\\.${from}\\b`, "g");
    const calls = (renamed.match(asProperty) || []).length;
    if (calls === 0 || new RegExp(`["'\`]${from}["'\`]`).test(renamed)) {
      throw new Error(`short-imports: the glue calls ${from} ${calls} times as wasm.${from}, or also names it in a string`);
    }
    renamed = renamed.replace(asProperty, `.${to}`);
  }
  return renamed;
}
