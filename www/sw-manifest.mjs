// Trunk post-build hook: writes the release's file list and version into the built sw.js.
// The version is a hash of every built file, so any change to the page makes a new worker.
import { createHash } from "node:crypto";
import { readdirSync, readFileSync, statSync, writeFileSync } from "node:fs";
import { join, relative, sep } from "node:path";

const staging = process.env.TRUNK_STAGING_DIR;
if (!staging) {
  console.error("sw-manifest: TRUNK_STAGING_DIR is not set (run by trunk)");
  process.exit(1);
}
const release = process.env.TRUNK_PROFILE === "release";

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
