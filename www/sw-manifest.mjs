// Trunk post-build hook: in a release, minifies the wasm-bindgen glue (which Trunk's own
// minification leaves as it is) and updates its integrity hash in index.html; then writes the
// release's file list and version into the built sw.js. The version is a hash of every built
// file, so any change to the page makes a new worker.
import { createHash } from "node:crypto";
import { createRequire } from "node:module";
import { readdirSync, readFileSync, statSync, writeFileSync } from "node:fs";
import { join, relative, sep } from "node:path";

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
  const glue = readdirSync(staging).filter((n) => /^app-[0-9a-f]+\.js$/.test(n));
  const minifier = terser();
  if (glue.length !== 1 || !minifier) {
    console.error(`sw-manifest: glue not minified (${glue.length} glue files; terser ${minifier ? "found" : "not installed: run .ci/setup.sh"})`);
  } else {
    const path = join(staging, glue[0]);
    const source = readFileSync(path);
    const { code } = await minifier.minify(source.toString("utf8"), { module: true, compress: true, mangle: true });
    const indexPath = join(staging, "index.html");
    const index = readFileSync(indexPath, "utf8");
    if (!index.includes(sri(source))) {
      console.error("sw-manifest: index.html does not carry the glue's integrity hash; glue left as it is");
    } else {
      writeFileSync(path, code);
      writeFileSync(indexPath, index.replace(sri(source), sri(Buffer.from(code))));
      console.log(`sw-manifest: ${glue[0]} minified, ${source.length} → ${code.length} bytes`);
    }
  }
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
