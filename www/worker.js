// DamperLab's analysis worker: the page's own WebAssembly module, off the main thread, for
// models too large to analyse within a frame (src/ui/worker.rs). The page names its module's
// URLs (hashed by the build) in each message; the bin's main() does nothing here (no window).
let module;
self.onmessage = async (event) => {
  const { glue, wasm, id, model, quantity } = event.data;
  try {
    if (!module) {
      module = import(glue).then(async (m) => {
        await m.default({ module_or_path: wasm });
        return m;
      });
    }
    const m = await module;
    // With dashpots, first the results without the damped poles (the long part), then all.
    const first = (partial) => self.postMessage({ id, result: partial, partial: true }, [partial.buffer]);
    // A Float64Array already (the glue copies the module's Vec<f64> out of its memory).
    const result = m.analyse_model(model, quantity, first);
    self.postMessage({ id, result }, [result.buffer]);
  } catch (e) {
    self.postMessage({ id, error: String((e && e.message) || e) });
  }
};
