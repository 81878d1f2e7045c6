// The release build's import renaming (www/short-imports.mjs), on a small module written out
// byte by byte here: it still instantiates and computes with the renamed glue, every byte
// outside the import section is kept, and a glue that does not match is refused.
// (The page itself is instantiated this way in every browser test of a release build.)
import { test } from "node:test";
import assert from "node:assert/strict";
import { renameKeys, renameUses, shortName, shortenImports } from "../www/short-imports.mjs";

const ONE = "__wbg_one_0123456789abcdef";
const TWO = "__wbg_two_fedcba9876543210";
const SHIM = "wasm_bindgen_0123abcd___convert__closures_____invoke___i32__true_";

const text = (s) => [s.length, ...Buffer.from(s)];
const section = (id, bytes) => [id, bytes.length, ...bytes];

/// Imports ONE and TWO (() -> i32) and a memory from "./g.js", exports sum() = ONE() + TWO(),
/// also under a closure shim's name.
function module() {
  const imports = [3,
    ...text("./g.js"), ...text(ONE), 0x00, 0x00,
    ...text("./g.js"), ...text("memory"), 0x02, 0x00, 0x01,
    ...text("./g.js"), ...text(TWO), 0x00, 0x00];
  const code = [1, 7, 0x00, 0x10, 0x00, 0x10, 0x01, 0x6a, 0x0b];
  return Buffer.from([0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00,
    ...section(1, [1, 0x60, 0x00, 0x01, 0x7f]),
    ...section(2, imports),
    ...section(3, [1, 0]),
    ...section(7, [2, ...text("sum"), 0x00, 2, ...text(SHIM), 0x00, 2]),
    ...section(10, code)]);
}

const glue = `const imports = {
  ${ONE}: function() { return 40; },
  ${TWO}: () => 2,
};
return imports;`;

test("a module with shortened imports runs with the renamed glue", async () => {
  const original = module();
  const { wasm, names, exports } = shortenImports(original);
  assert.deepEqual([...names], [[ONE, "a"], [TWO, "b"]]);
  assert.ok(wasm.length < original.length - 40, `${original.length} → ${wasm.length} bytes`);
  const imports = new Function(renameKeys(glue, names))();
  assert.deepEqual(Object.keys(imports), ["a", "b"]);
  assert.deepEqual([...exports], [[SHIM, "_a"]]);
  const memory = new WebAssembly.Memory({ initial: 1 });
  const { instance } = await WebAssembly.instantiate(wasm, { "./g.js": { ...imports, memory } });
  assert.equal(instance.exports.sum(), 42);
  // The shim is renamed, with the glue's call of it; other exports keep their names.
  const call = new Function("wasm", renameUses(`return wasm.${SHIM}();`, exports));
  assert.equal(call(instance.exports), 42);
  assert.equal(instance.exports[SHIM], undefined);
  // The old names are gone from both sides: the original glue no longer links.
  await assert.rejects(WebAssembly.instantiate(wasm, { "./g.js": { ...new Function(glue)(), memory } }),
    WebAssembly.LinkError);
  // Every section but the imports is copied byte for byte (here: all after the import section).
  // Every section but the imports and exports is copied byte for byte.
  const code = (b) => b.subarray(b.lastIndexOf(Buffer.from([10, 9, 1, 7])));
  assert.deepEqual(code(wasm), code(original));
  assert.equal(code(wasm).length, 11);
});

test("a glue that does not hold each name exactly once as a key is refused", () => {
  const { names } = shortenImports(module());
  assert.throws(() => renameKeys(glue.replace(TWO, "__wbg_other_0000000000000000"), names), /__wbg_two/);
  assert.throws(() => renameKeys(glue + `\n// ${ONE}`, names), /2 times/);
  assert.throws(() => renameKeys(glue.replace(`${ONE}:`, `x: ${ONE},`), names), /not once as a key/);
});

test("a glue that uses a renamed export other than as wasm.<name> is refused", () => {
  const { exports } = shortenImports(module());
  assert.throws(() => renameUses("return 1;", exports), /0 times/);
  assert.throws(() => renameUses(`wasm.${SHIM}(); wasm["${SHIM}"]();`, exports), /in a string/);
  // The glue's own wrapper of the same name is a local name, left as it is.
  const wrapped = `function ${SHIM}() { return wasm.${SHIM}(); }`;
  assert.equal(renameUses(wrapped, exports), `function ${SHIM}() { return wasm._a(); }`);
});

test("the short names are distinct JavaScript identifiers", () => {
  const seen = new Set();
  for (let n = 0; n < 5000; n++) {
    const name = shortName(n);
    assert.match(name, /^[a-zA-Z]+$/);
    assert.ok(!seen.has(name), `${name} twice`);
    seen.add(name);
  }
  assert.deepEqual([0, 25, 26, 51, 52, 53].map(shortName), ["a", "z", "A", "Z", "aa", "ab"]);
});
