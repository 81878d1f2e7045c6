// Trunk post-build hook: in a release, shortens the names the module imports from its glue and
// of the closure shims it exports to it (short-imports.mjs), minifies the wasm-bindgen glue
// (which Trunk's own minification leaves as it is), and updates both integrity hashes in
// index.html; then writes the release's file list and version into the built sw.js. The
// version is a hash of every built file, so any change to the page makes a new worker.
import { createHash } from "node:crypto";
import { createRequire } from "node:module";
import { readdirSync, readFileSync, statSync, writeFileSync } from "node:fs";
import { join, relative, sep } from "node:path";
import { renameKeys, renameUses, shortenImports } from "./short-imports.mjs";

const staging = process.env.TRUNK_STAGING_DIR;
if (!staging) {
  console.error("sw-manifest: TRUNK_STAGING_DIR is not set (run by trunk)");
  process.exit(1);
}
const release = process.env.TRUNK_PROFILE === "release";

/// Terser, from the tools .ci/setup.sh installs (DAMPERLAB_TOOLS), else from NODE_PATH.
function terser() {
  const dirs = [process.env.DAMPERLAB_TOOLS && join(process.env.DAMPERLAB_TOOLS, "npm/node_modules"),
    ...(process.env.NODE_PATH || "").split(":")].filter(Boolean);
  const require = createRequire(import.meta.url);
  for (const dir of dirs) {
    try { return require(join(dir, "terser")); } catch { /* next */ }
  }
  return null;
}

const sri = (bytes) => "sha384-" + createHash("sha384").update(bytes).digest("base64");

if (release) {
  const only = (pattern) => readdirSync(staging).filter((n) => pattern.test(n));
  const [glue, wasm] = [only(/^app-[0-9a-f]+\.js$/), only(/^app-[0-9a-f]+_bg\.wasm$/)];
  if (glue.length !== 1 || wasm.length !== 1) {
    console.error(`sw-manifest: expected one glue and one module, found ${glue.length} and ${wasm.length}`);
    process.exit(1);
  }
  const indexPath = join(staging, "index.html");
  let index = readFileSync(indexPath, "utf8");
  const module = readFileSync(join(staging, wasm[0]));
  const source = readFileSync(join(staging, glue[0]));
  // Both files are rewritten or neither: index.html must carry both integrity hashes.
  for (const [name, bytes] of [[wasm[0], module], [glue[0], source]]) {
    if (!index.includes(sri(bytes))) {
      console.error(`sw-manifest: index.html does not carry the integrity hash of ${name}`);
      process.exit(1);
    }
  }
  // Writes a rewritten file and puts its integrity hash where the old one was.
  const rewrite = (name, before, after) => {
    writeFileSync(join(staging, name), after);
    index = index.replace(sri(before), sri(after));
  };
  let short, code;
  try {
    const shortened = shortenImports(module);
    short = shortened.wasm;
    code = renameUses(renameKeys(source.toString("utf8"), shortened.names), shortened.exports);
  } catch (e) {
    console.error(`sw-manifest: ${e.message}`);
    process.exit(1);
  }
  const minifier = terser();
  if (minifier) {
    code = (await minifier.minify(code, { module: true, compress: true, mangle: true })).code;
  } else {
    console.error("sw-manifest: glue not minified (terser not installed: run .ci/setup.sh)");
  }
  rewrite(wasm[0], module, short);
  rewrite(glue[0], source, Buffer.from(code));
  writeFileSync(indexPath, index);
  console.log(`sw-manifest: imports shortened, ${wasm[0]} ${module.length} → ${short.length} bytes; ` +
    `${glue[0]} ${minifier ? "minified" : "renamed"}, ${source.length} → ${code.length} bytes`);
}

function walk(dir) {
  return readdirSync(dir).flatMap((name) => {
    const path = join(dir, name);
    return statSync(path).isDirectory() ? walk(path) : [path];
  });
}

const files = walk(staging)
  .map((path) => relative(staging, path).split(sep).join("/"))
  .filter((name) => name !== "sw.js")
  .sort();
const hash = createHash("sha256");
for (const name of files) {
  hash.update(name);
  hash.update(readFileSync(join(staging, name)));
}
const version = release ? hash.digest("hex").slice(0, 16) : "development";
const list = ["./", ...files.map((name) => "./" + name)];
const swPath = join(staging, "sw.js");
const sw = readFileSync(swPath, "utf8")
  .replace("__DAMPERLAB_VERSION__", version)
  .replace('["__DAMPERLAB_FILES__"]', JSON.stringify(list));
writeFileSync(swPath, sw);
console.log(`sw-manifest: ${files.length} files, version ${version}`);
