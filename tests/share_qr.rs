//! QR codes of share links: the symbol's version and error correction for known lengths (the
//! capacities of the QR standard's table), a link too long for any symbol reported rather than
//! a panic, the SVG drawing exactly the dark modules, and — natively — the drawn code read back
//! to the link by an independent decoder (`rqrr`).

use damperlab::share::qr::{self, Ecc, QUIET_ZONE, QrSymbol};
use wasm_bindgen_test::wasm_bindgen_test;

/// Byte-mode capacities from the QR standard (ISO/IEC 18004, table 7): versions 1, 2, 15, 16
/// and 40 at levels L, M, Q, H.
const CAPACITY: [(u8, [usize; 4]); 5] = [
    (1, [17, 14, 11, 7]),
    (2, [32, 26, 20, 14]),
    (15, [520, 412, 292, 220]),
    (16, [586, 450, 322, 250]),
    (40, [2953, 2331, 1663, 1273]),
];
const LEVELS: [Ecc; 4] = [Ecc::Low, Ecc::Medium, Ecc::Quartile, Ecc::High];

/// Text of `n` bytes that QR codes in byte mode (lowercase, like a link's data).
fn text(n: usize) -> String {
    "abcdefghijklmnopqrstuvwxyz"
        .chars()
        .cycle()
        .take(n)
        .collect()
}

#[wasm_bindgen_test(unsupported = test)]
fn versions_and_levels_follow_the_standards_capacities() {
    // At the capacity of a level within version 15, that level; one byte more, the next lower.
    for (version, caps) in CAPACITY.iter().filter(|(v, _)| *v <= 15) {
        for (level, &cap) in LEVELS.iter().zip(caps).rev() {
            let s = qr::encode(&text(cap)).unwrap();
            assert_eq!(s.size, 17 + 4 * s.version as usize);
            assert!(s.ecc >= *level, "{cap} bytes: {:?}", s.ecc);
            if *version == 15 {
                assert_eq!((s.version, s.ecc), (15, *level), "{cap} bytes");
            }
            if *level != Ecc::Low && *version == 15 {
                let s = qr::encode(&text(cap + 1)).unwrap();
                assert!(s.ecc < *level, "{} bytes: {:?}", cap + 1, s.ecc);
                assert!(!s.too_dense());
            }
        }
    }
    let s = qr::encode(&text(7)).unwrap();
    assert_eq!((s.version, s.ecc), (1, Ecc::High));
    let s = qr::encode(&text(8)).unwrap();
    assert_eq!((s.version, s.ecc), (2, Ecc::High));
    // Beyond version 15 even at L: the smallest symbol, at L, flagged too dense.
    let s = qr::encode(&text(521)).unwrap();
    assert_eq!((s.version, s.ecc), (16, Ecc::Low));
    assert!(s.too_dense());
    let s = qr::encode(&text(2953)).unwrap();
    assert_eq!((s.version, s.ecc, s.size), (40, Ecc::Low, 177));
}

#[wasm_bindgen_test(unsupported = test)]
fn a_link_too_long_for_any_symbol_is_reported() {
    let e = qr::encode(&text(2954)).unwrap_err();
    assert_eq!(e.bytes, 2954);
    assert!(
        e.to_string()
            .starts_with("the link is too long for a QR code (2954 characters"),
        "{e}"
    );
    // Only an edited model's link can be that long (a built-in one's is short): the file is
    // what to share, not "the short example link" it does not have.
    assert!(
        e.to_string().ends_with("share the model file instead"),
        "{e}"
    );
    let e = qr::encode(&text(10_000_000)).unwrap_err();
    assert_eq!(e.bytes, 10_000_000);
}

/// The rectangles of an SVG path made of `M{x} {y}h{w}v1h-{w}z` runs.
fn rectangles(d: &str) -> Vec<(usize, usize, usize)> {
    d.split('M')
        .filter(|s| !s.is_empty())
        .map(|run| {
            let (x, rest) = run.split_once(' ').unwrap();
            let (y, rest) = rest.split_once('h').unwrap();
            let (w, rest) = rest.split_once('v').unwrap();
            assert_eq!(rest, format!("1h-{w}z"), "{run}");
            (x.parse().unwrap(), y.parse().unwrap(), w.parse().unwrap())
        })
        .collect()
}

/// The symbol as the SVG draws it: module (x, y) of the image, quiet zone included.
fn drawn(symbol: &QrSymbol) -> (usize, Vec<bool>) {
    let svg = qr::svg(symbol);
    let side = symbol.size + 2 * QUIET_ZONE;
    assert!(svg.starts_with(&format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {side} {side}\""
    )));
    let d = svg
        .split(" d=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let mut image = vec![false; side * side];
    for (x, y, w) in rectangles(d) {
        for i in x..x + w {
            assert!(!image[y * side + i], "module ({i}, {y}) drawn twice");
            image[y * side + i] = true;
        }
    }
    (side, image)
}

#[wasm_bindgen_test(unsupported = test)]
fn the_svg_draws_exactly_the_dark_modules_and_the_finder_patterns() {
    let symbol = qr::encode("https://example.org/damperlab/#example=paper-block-damper").unwrap();
    let (side, image) = drawn(&symbol);
    for y in 0..side {
        for x in 0..side {
            let module =
                (x >= QUIET_ZONE && y >= QUIET_ZONE) && symbol.dark(x - QUIET_ZONE, y - QUIET_ZONE);
            assert_eq!(image[y * side + x], module, "({x}, {y})");
        }
    }
    // The three finder patterns: a dark 7 × 7 ring, a light ring, a dark 3 × 3 centre.
    let n = symbol.size;
    for (cx, cy) in [(0, 0), (n - 7, 0), (0, n - 7)] {
        for dy in 0..7 {
            for dx in 0..7 {
                let d = (dx as i32 - 3).abs().max((dy as i32 - 3).abs());
                assert_eq!(symbol.dark(cx + dx, cy + dy), d != 2, "({dx}, {dy})");
            }
        }
    }
    // The timing pattern between them alternates.
    for i in 8..n - 8 {
        assert_eq!(symbol.dark(i, 6), i % 2 == 0);
        assert_eq!(symbol.dark(6, i), i % 2 == 0);
    }
    assert_eq!(
        qr::runs(&symbol).iter().map(|r| r.len).sum::<usize>(),
        (0..n * n).filter(|i| symbol.dark(i % n, i / n)).count()
    );
}

/// Reads the SVG's drawing back to text with an independent decoder.
#[cfg(not(target_arch = "wasm32"))]
fn read_back(symbol: &QrSymbol) -> (String, u8, Ecc) {
    let (side, image) = drawn(symbol);
    let scale = 4;
    let px = side * scale;
    let mut img = rqrr::PreparedImage::prepare_from_greyscale(px, px, |x, y| {
        if image[(y / scale) * side + x / scale] {
            0
        } else {
            255
        }
    });
    let grids = img.detect_grids();
    assert_eq!(grids.len(), 1, "one code in the image");
    let (meta, content) = grids[0].decode().expect("the code decodes");
    // The format bits' order: M = 0, L = 1, H = 2, Q = 3.
    let ecc = [Ecc::Medium, Ecc::Low, Ecc::High, Ecc::Quartile][meta.ecc_level as usize];
    (content, meta.version.0 as u8, ecc)
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_drawn_codes_of_links_read_back_to_the_links() {
    use damperlab::catalog;
    use damperlab::share::{self, LinkView};
    let base = "https://teaching.example.org/vibration/damperlab/";
    let view = LinkView {
        mode: 2,
        excitation_hz: Some(5.9974),
        ..LinkView::default()
    };
    println!(
        "{:<22} {:>6} {:>8} {:>6}",
        "model", "chars", "version", "level"
    );
    for entry in catalog::MODELS {
        let (file, _) = catalog::load(entry.slug).unwrap();
        let mut bare = file.clone();
        bare.description = None;
        for link in [
            share::link(&file, &view),
            share::full_link(&file, &view),
            share::full_link(&bare, &view),
        ] {
            let url = format!("{base}{link}");
            let symbol = qr::encode(&url).unwrap();
            let (content, version, ecc) = read_back(&symbol);
            assert_eq!(content, url);
            assert_eq!((version, ecc), (symbol.version, symbol.ecc));
            println!(
                "{:<22} {:>6} {:>8} {:>6}{}",
                entry.slug,
                url.len(),
                symbol.version,
                symbol.ecc.name(),
                if symbol.too_dense() {
                    "  too dense"
                } else {
                    ""
                }
            );
        }
    }
    for n in [7, 221, 1000, 2953] {
        let symbol = qr::encode(&text(n)).unwrap();
        assert_eq!(read_back(&symbol).0, text(n));
    }
}
