// The release build's import renaming (www/short-imports.mjs), on a small module written out
// byte by byte here: it still instantiates and computes with the renamed glue, every byte
// outside the import section is kept, and a glue that does not match is refused.
// (The page itself is instantiated this way in every browser test of a release build.)
import { test } from "node:test";
import assert from "node:assert/strict";
import { renameKeys, shortName, shortenImports } from "../www/short-imports.mjs";

const ONE = "__wbg_one_0123456789abcdef";
const TWO = "__wbg_two_fedcba9876543210";

const text = (s) => [s.length, ...Buffer.from(s)];
const section = (id, bytes) => [id, bytes.length, ...bytes];

/// Imports ONE and TWO (() -> i32) and a memory from "./g.js", exports sum() = ONE() + TWO().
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
    ...section(7, [1, ...text("sum"), 0x00, 2]),
    ...section(10, code)]);
}

const glue = `const imports = {
  ${ONE}: function() { return 40; },
  ${TWO}: () => 2,
};
return imports;`;

test("a module with shortened imports runs with the renamed glue", async () => {
  const original = module();
  const { wasm, names } = shortenImports(original);
  assert.deepEqual([...names], [[ONE, "a"], [TWO, "b"]]);
  assert.ok(wasm.length < original.length - 40, `${original.length} → ${wasm.length} bytes`);
  const imports = new Function(renameKeys(glue, names))();
  assert.deepEqual(Object.keys(imports), ["a", "b"]);
  const memory = new WebAssembly.Memory({ initial: 1 });
  const { instance } = await WebAssembly.instantiate(wasm, { "./g.js": { ...imports, memory } });
  assert.equal(instance.exports.sum(), 42);
  // The old names are gone from both sides: the original glue no longer links.
  await assert.rejects(WebAssembly.instantiate(wasm, { "./g.js": { ...new Function(glue)(), memory } }),
    WebAssembly.LinkError);
  // Every section but the imports is copied byte for byte (here: all after the import section).
  const tail = (b) => b.subarray(b.indexOf(Buffer.from([3, 2, 1, 0])));
  assert.deepEqual(tail(wasm), tail(original));
});

test("a glue that does not hold each name exactly once as a key is refused", () => {
  const { names } = shortenImports(module());
  assert.throws(() => renameKeys(glue.replace(TWO, "__wbg_other_0000000000000000"), names), /__wbg_two/);
  assert.throws(() => renameKeys(glue + `\n// ${ONE}`, names), /2 times/);
  assert.throws(() => renameKeys(glue.replace(`${ONE}:`, `x: ${ONE},`), names), /not once as a key/);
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
