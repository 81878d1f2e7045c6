//! QR codes of share links, for the projector: the symbol (by the `qrcodegen` crate) and a
//! plain SVG rendering of it that the page draws as it is.
//!
//! The error correction is the highest level whose symbol stays within
//! [`MAX_SCANNABLE_VERSION`] (77 modules a side), since a projected code loses modules to glare
//! and heads; when even the lowest level needs a larger symbol, the lowest level is used (the
//! smallest symbol) and [`QrSymbol::too_dense`] says that the back of a lecture hall will not
//! read it.

use std::fmt;

use qrcodegen::{DataTooLong, QrCode, QrCodeEcc, QrSegment, Version};

/// Largest symbol version readable from the back of a lecture hall (a side of 17 + 4·15 = 77
/// modules).
pub const MAX_SCANNABLE_VERSION: u8 = 15;
/// Width of the light margin around a symbol that the standard asks for (modules).
pub const QUIET_ZONE: usize = 4;

/// Error-correction level: the share of a damaged symbol that can be restored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Ecc {
    /// About 7 %.
    Low,
    /// About 15 %.
    Medium,
    /// About 25 %.
    Quartile,
    /// About 30 %.
    High,
}

impl Ecc {
    pub fn name(self) -> &'static str {
        match self {
            Ecc::Low => "L",
            Ecc::Medium => "M",
            Ecc::Quartile => "Q",
            Ecc::High => "H",
        }
    }

    fn qrcodegen(self) -> QrCodeEcc {
        match self {
            Ecc::Low => QrCodeEcc::Low,
            Ecc::Medium => QrCodeEcc::Medium,
            Ecc::Quartile => QrCodeEcc::Quartile,
            Ecc::High => QrCodeEcc::High,
        }
    }
}

/// A QR symbol: a square of dark and light modules.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QrSymbol {
    /// Version 1 to 40; the side is `17 + 4 · version` modules.
    pub version: u8,
    pub ecc: Ecc,
    /// Modules a side.
    pub size: usize,
    /// Row by row, `true` for dark.
    modules: Vec<bool>,
}

impl QrSymbol {
    /// Whether the module in column `x`, row `y` is dark (outside the symbol: light).
    pub fn dark(&self, x: usize, y: usize) -> bool {
        x < self.size && y < self.size && self.modules[y * self.size + x]
    }

    /// Too dense to scan from the back of a lecture hall (beyond [`MAX_SCANNABLE_VERSION`]).
    pub fn too_dense(&self) -> bool {
        self.version > MAX_SCANNABLE_VERSION
    }
}

/// A link too long for any QR symbol.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QrError {
    /// The text's length (bytes).
    pub bytes: usize,
}

impl fmt::Display for QrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the link is too long for a QR code ({} characters; a QR code holds at most 2953): share the model file instead",
            self.bytes
        )
    }
}

impl std::error::Error for QrError {}

/// The symbol for `text` (the page's address followed by the link): the highest error
/// correction that fits within [`MAX_SCANNABLE_VERSION`], else the lowest (the smallest
/// symbol, flagged too dense).
pub fn encode(text: &str) -> Result<QrSymbol, QrError> {
    // The most any symbol holds (digits only); longer text is refused before it is segmented.
    if text.len() > 7089 {
        return Err(QrError { bytes: text.len() });
    }
    let segments = QrSegment::make_segments(text);
    let at = |ecc: Ecc, max: u8| -> Result<QrCode, DataTooLong> {
        QrCode::encode_segments_advanced(
            &segments,
            ecc.qrcodegen(),
            Version::MIN,
            Version::new(max),
            None,
            false,
        )
    };
    let code = [Ecc::High, Ecc::Quartile, Ecc::Medium, Ecc::Low]
        .into_iter()
        .find_map(|ecc| at(ecc, MAX_SCANNABLE_VERSION).ok().map(|c| (c, ecc)))
        .or_else(|| {
            at(Ecc::Low, Version::MAX.value())
                .ok()
                .map(|c| (c, Ecc::Low))
        });
    let Some((code, ecc)) = code else {
        return Err(QrError { bytes: text.len() });
    };
    let size = code.size() as usize;
    let mut modules = Vec::with_capacity(size * size);
    for y in 0..size as i32 {
        for x in 0..size as i32 {
            modules.push(code.get_module(x, y));
        }
    }
    Ok(QrSymbol {
        version: code.version().value(),
        ecc,
        size,
        modules,
    })
}

/// A horizontal run of dark modules: `len` modules from column `x` in row `y`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Run {
    pub x: usize,
    pub y: usize,
    pub len: usize,
}

/// The dark modules as horizontal runs, row by row: one rectangle each for a canvas.
pub fn runs(symbol: &QrSymbol) -> Vec<Run> {
    let mut out = Vec::new();
    for y in 0..symbol.size {
        let mut x = 0;
        while x < symbol.size {
            if symbol.dark(x, y) {
                let start = x;
                while x < symbol.size && symbol.dark(x, y) {
                    x += 1;
                }
                out.push(Run {
                    x: start,
                    y,
                    len: x - start,
                });
            } else {
                x += 1;
            }
        }
    }
    out
}

/// The dark modules as one SVG path in module units, offset by `margin` modules:
/// `M{x} {y}h{len}v1h-{len}z` per run.
pub fn svg_path(symbol: &QrSymbol, margin: usize) -> String {
    let mut d = String::new();
    for r in runs(symbol) {
        d.push_str(&format!(
            "M{} {}h{}v1h-{}z",
            r.x + margin,
            r.y + margin,
            r.len,
            r.len
        ));
    }
    d
}

/// A complete SVG image of the symbol with its quiet zone: black on white, scaled by the
/// viewer (`viewBox` in modules, `crispEdges` so that modules stay sharp).
pub fn svg(symbol: &QrSymbol) -> String {
    let side = symbol.size + 2 * QUIET_ZONE;
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {side} {side}\" shape-rendering=\"crispEdges\"><rect width=\"{side}\" height=\"{side}\" fill=\"#fff\"/><path fill=\"#000\" d=\"{}\"/></svg>",
        svg_path(symbol, QUIET_ZONE)
    )
}
