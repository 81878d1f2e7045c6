// DamperLab's service worker: cache-first for this release's files, so that the page works
// offline after the first visit. The build (www/sw-manifest.mjs) fills in the release's
// version and file list; a new release means a new worker, which waits until the page asks
// it to take over ("a new version is available — reload").
const VERSION = "__DAMPERLAB_VERSION__";
const FILES = ["__DAMPERLAB_FILES__"];
const CACHE = "damperlab-" + VERSION;
const DEVELOPMENT = VERSION === "development";

self.addEventListener("install", (event) => {
  if (DEVELOPMENT) { return; }
  event.waitUntil(caches.open(CACHE).then((cache) => cache.addAll(FILES)));
});

self.addEventListener("activate", (event) => {
  event.waitUntil(
    caches.keys()
      .then((keys) => Promise.all(keys
        .filter((key) => key.startsWith("damperlab-") && key !== CACHE)
        .map((key) => caches.delete(key))))
      .then(() => self.clients.claim()),
  );
});

self.addEventListener("message", (event) => {
  if (event.data === "skip-waiting") { self.skipWaiting(); }
});

self.addEventListener("fetch", (event) => {
  const request = event.request;
  if (DEVELOPMENT || request.method !== "GET" || new URL(request.url).origin !== self.location.origin) { return; }
  event.respondWith(
    caches.open(CACHE).then((cache) =>
      cache.match(request, { ignoreSearch: request.mode === "navigate" }).then((hit) => hit || fetch(request))),
  );
});
