//! Share links: a model and a view carried in a URL fragment, so that a link opens the same page
//! anywhere, with no server.
//!
//! A fragment is a list of `&`-separated parts (documented in `docs/share-links.md`):
//!
//! - `m1.<data>` — the whole model file: `<data>` is the compact JSON of the [`ModelFile`],
//!   compressed by deflate in a zlib wrapper (RFC 1950, whose Adler-32 checksum catches a
//!   damaged link) and written in URL-safe base64 without padding. `1` is the version of this
//!   container; the model inside carries its own format version and is migrated like a file.
//! - `example=<slug>` — instead, a built-in model of [`crate::catalog`] left unchanged: a short
//!   link.
//! - the view as `key=value` pairs ([`LinkView`]), a missing key taking its default:
//!   `mode=2&anim=forced&hz=12.5&q=vel&scale=linear&hide=0,2`.
//! - flags: `embed` (the page shows only the model view and the chart). Other keys are ignored,
//!   so that a link from a newer DamperLab with a setting this one lacks still opens.
//!
//! Decoding is defensive, because a link is input from anyone: a fragment over
//! [`MAX_FRAGMENT_BYTES`] is refused before it is read, inflating stops at
//! [`MAX_INFLATED_BYTES`], and the model passes the same gate as a file
//! ([`ModelFile::from_value`], then [`Model::check`]). Every failure is a [`ShareError`] that a
//! student can read. The work is linear in the fragment's length, so even a hostile link
//! decodes or fails in about a millisecond.
//!
//! This module uses the model, the catalog, serde_json and its compression and base64 crates,
//! and nothing of the web: the page maps its own view onto [`LinkView`].

pub mod qr;

use std::fmt;

use base64::Engine as _;
use base64::engine::{DecodePaddingMode, GeneralPurpose, GeneralPurposeConfig};
use miniz_oxide::inflate::TINFLStatus;

use crate::catalog;
use crate::model::{Model, ModelError, ModelFile};

/// The version of the link container written by this code (the `1` of `m1.`).
pub const LINK_VERSION: u64 = 1;
/// Longest fragment read (bytes); a longer one is refused before decoding.
pub const MAX_FRAGMENT_BYTES: usize = 16 * 1024;
/// Largest model text a link may unpack to (bytes). A fragment of 16 KB holds at most about
/// 12 KB of deflate data; real models compress 5 to 30 times, so this leaves room for any of
/// them, while a deflate bomb (up to 1032 times) stops here.
pub const MAX_INFLATED_BYTES: usize = 1 << 20;
/// Length above which a link does not fit a chat message (characters).
pub const CHAT_LIMIT: usize = 2000;
/// Highest mode number a link may select (three DOFs of each of the most bodies accepted).
pub const MAX_MODE: usize = 3 * crate::model::check::MAX_BODIES;
/// The flag that asks for the embed mode.
pub const EMBED_FLAG: &str = "embed";

/// deflate level: the best compression (links are small, so its cost is a millisecond).
const LEVEL: u8 = 10;

/// URL-safe base64, written without padding; padding is accepted when reading (some tools
/// add it).
const BASE64: GeneralPurpose = GeneralPurpose::new(
    &base64::alphabet::URL_SAFE,
    GeneralPurposeConfig::new()
        .with_encode_padding(false)
        .with_decode_padding_mode(DecodePaddingMode::Indifferent),
);

/// What the model view animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Animation {
    /// The selected natural mode.
    Mode,
    /// The steady forced response at the excitation frequency.
    Forced,
}

/// The response quantity of the chart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Displacement,
    Velocity,
    Acceleration,
}

/// The view a link carries: what the page shows of the model.
///
/// The page maps its own view onto it in a few lines, for example
/// `LinkView { mode: v.mode + 1, excitation_hz: Some(v.excitation_hz), … }` and back with
/// `mode - 1` and the model's default frequency when `excitation_hz` is `None`; mode numbers
/// beyond the model's modes, frequencies outside its sweep and hidden outputs it lacks are
/// brought into range by the page, as for any model.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkView {
    /// Selected mode, counted from 1 as the table shows it (`mode=`; default 1).
    pub mode: usize,
    /// `anim=mode|forced` (default `mode`).
    pub animation: Animation,
    /// Excitation frequency of the chart's cursor and the forced animation (Hz) (`hz=`); `None`:
    /// the page's default for the model.
    pub excitation_hz: Option<f64>,
    /// `q=disp|vel|acc` (default `disp`).
    pub quantity: Quantity,
    /// Logarithmic amplitude axis (`scale=log|linear`; default `log`).
    pub log_scale: bool,
    /// Outputs hidden from the chart, by index from 0 in the chart's list of outputs, each
    /// once (`hide=0,2`; default none).
    pub hidden: Vec<usize>,
}

impl Default for LinkView {
    fn default() -> Self {
        LinkView {
            mode: 1,
            animation: Animation::Mode,
            excitation_hz: None,
            quantity: Quantity::Displacement,
            log_scale: true,
            hidden: Vec::new(),
        }
    }
}

/// A decoded fragment.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The model the link carries; `None` for a fragment without one (such as `#embed`).
    pub model: Option<LinkModel>,
    pub view: LinkView,
    /// The `embed` flag.
    pub embed: bool,
}

/// A model from a link, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkModel {
    pub file: ModelFile,
    pub model: Model,
    /// The built-in model's slug, for a short link.
    pub example: Option<&'static str>,
}

/// Why a link cannot be opened, in words for the student who followed it.
#[derive(Clone, Debug, PartialEq)]
pub enum ShareError {
    /// The fragment is longer than [`MAX_FRAGMENT_BYTES`].
    TooLong { bytes: usize },
    /// The link container or the model format is newer than this code reads.
    Newer {
        what: &'static str,
        version: u64,
        reads: u64,
    },
    /// The link names a built-in model this DamperLab does not have.
    UnknownExample(String),
    /// The link is cut short, changed or not a DamperLab link; says what is wrong.
    Damaged(String),
    /// The link unpacks to a model that does not pass the checks.
    Invalid(ModelError),
}

impl fmt::Display for ShareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShareError::TooLong { bytes } => write!(
                f,
                "this link is too long to open ({bytes} characters; at most {MAX_FRAGMENT_BYTES}): ask for the model as a file instead"
            ),
            ShareError::Newer {
                what,
                version,
                reads,
            } => write!(
                f,
                "this link was made with a newer DamperLab ({what} version {version}; this one reads up to {reads}): reload the page to get the newer DamperLab, or ask for the model as a file"
            ),
            ShareError::UnknownExample(slug) => write!(
                f,
                "this link opens the built-in model \"{slug}\", which this DamperLab does not have (the link may be from a newer DamperLab, or mistyped)"
            ),
            ShareError::Damaged(reason) => write!(f, "this link is damaged: {reason}"),
            ShareError::Invalid(e) => {
                write!(f, "this link's model is not valid: {}", e.first())?;
                match e.count() {
                    1 => Ok(()),
                    2 => write!(f, " (and 1 more problem)"),
                    n => write!(f, " (and {} more problems)", n - 1),
                }
            }
        }
    }
}

impl std::error::Error for ShareError {}

fn damaged(reason: impl Into<String>) -> ShareError {
    ShareError::Damaged(reason.into())
}

// ---------------------------------------------------------------------------------------------
// Writing links

/// The link for a model and view: the short `#example=…` when `file` is a built-in model left
/// unchanged, else the full `#m1.…`. Starts with `#`; the page puts its own address before it.
pub fn link(file: &ModelFile, view: &LinkView) -> String {
    match builtin_slug(file) {
        Some(slug) => example_link(slug, view),
        None => full_link(file, view),
    }
}

/// The full link: `#m1.<data>` and the view.
pub fn full_link(file: &ModelFile, view: &LinkView) -> String {
    let json = crate::model::file::json_text(file, false);
    let data = miniz_oxide::deflate::compress_to_vec_zlib(json.as_bytes(), LEVEL);
    let mut out = format!("#m{LINK_VERSION}.");
    BASE64.encode_string(&data, &mut out);
    write_view(&mut out, view);
    out
}

/// The short link of a built-in model: `#example=<slug>` and the view.
pub fn example_link(slug: &str, view: &LinkView) -> String {
    let mut out = format!("#example={slug}");
    write_view(&mut out, view);
    out
}

/// The built-in model that `file` is, unchanged: it gets a short link ([`catalog::unchanged`]).
pub fn builtin_slug(file: &ModelFile) -> Option<&'static str> {
    catalog::unchanged(file)
}

/// Appends the view's non-default settings as `&key=value` (and `hz` whenever it is given).
fn write_view(out: &mut String, view: &LinkView) {
    let default = LinkView::default();
    if view.mode != default.mode {
        out.push_str(&format!("&mode={}", view.mode));
    }
    if view.animation != default.animation {
        out.push_str("&anim=forced");
    }
    if let Some(hz) = view.excitation_hz {
        out.push_str("&hz=");
        out.push_str(&number(hz));
    }
    if view.quantity != default.quantity {
        out.push_str("&q=");
        out.push_str(quantity_name(view.quantity));
    }
    if !view.log_scale {
        out.push_str("&scale=linear");
    }
    if !view.hidden.is_empty() {
        let list: Vec<String> = view.hidden.iter().map(usize::to_string).collect();
        out.push_str("&hide=");
        out.push_str(&list.join(","));
    }
}

/// A number in the fewest digits that read back to the same bits: plain for everyday sizes,
/// with an exponent for very small or large ones (both read back by `str::parse`).
fn number(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn quantity_name(q: Quantity) -> &'static str {
    match q {
        Quantity::Displacement => "disp",
        Quantity::Velocity => "vel",
        Quantity::Acceleration => "acc",
    }
}

// ---------------------------------------------------------------------------------------------
// Reading links

/// Whether `fragment` asks for the embed mode, read without its model: a damaged link in a
/// course page's frame keeps the embed's layout while it says what is wrong.
pub fn asks_embed(fragment: &str) -> bool {
    fragment.len() <= MAX_FRAGMENT_BYTES
        && percent_decoded(fragment.strip_prefix('#').unwrap_or(fragment))
            .split('&')
            .any(|p| p == EMBED_FLAG)
}

/// Reads a fragment (with or without its leading `#`): the model it carries, checked, the view
/// and the flags. An empty fragment is a link with no model and the default view.
pub fn decode(fragment: &str) -> Result<Link, ShareError> {
    if fragment.len() > MAX_FRAGMENT_BYTES {
        return Err(ShareError::TooLong {
            bytes: fragment.len(),
        });
    }
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    let mut link = Link {
        model: None,
        view: LinkView::default(),
        embed: false,
    };
    let mut carried: Option<Carried> = None;
    // A chat or mail program may percent-encode the link (`example%3Dsdof%26mode%3D2`,
    // `m1%2E…`): it is read as it was written, separators too. (The model's data, URL-safe
    // base64, holds no `%` and no `&`, and no value holds an `&`.)
    let fragment = percent_decoded(fragment);
    for part in fragment.split('&').filter(|p| !p.is_empty()) {
        let next = if let Some((version, data)) = model_head(part) {
            Some(Carried::Data(version, data))
        } else if let Some((key, value)) = part.split_once('=') {
            if key == "example" {
                Some(Carried::Example(value))
            } else {
                read_setting(&mut link.view, key, value)?;
                None
            }
        } else {
            if part == EMBED_FLAG {
                link.embed = true;
            }
            None
        };
        if next.is_some() {
            if carried.is_some() {
                return Err(damaged("it carries two models"));
            }
            carried = next;
        }
    }
    link.model = match carried {
        None => None,
        Some(Carried::Example(slug)) => Some(open_example(slug)?),
        Some(Carried::Data(version, data)) => Some(open_data(version, data)?),
    };
    Ok(link)
}

/// `part` with its `%XX` escapes of ASCII characters decoded (others are kept as written).
fn percent_decoded(part: &str) -> std::borrow::Cow<'_, str> {
    if !part.contains('%') {
        return part.into();
    }
    let bytes = part.as_bytes();
    let mut out = String::with_capacity(part.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%'
            && let (Some(h), Some(l)) = (
                bytes.get(i + 1).copied().and_then(hex),
                bytes.get(i + 2).copied().and_then(hex),
            )
            && h < 8
        {
            out.push(char::from((h * 16 + l) as u8));
            i += 3;
        } else {
            // Whole characters: `part` is text, and a byte of a longer one is copied with it.
            let c = part[i..].chars().next().unwrap_or('\u{FFFD}');
            out.push(c);
            i += c.len_utf8().max(1);
        }
    }
    out.into()
}

enum Carried<'a> {
    Example(&'a str),
    /// The container version as written (digits) and the data after the dot.
    Data(&'a str, &'a str),
}

/// `m<digits>.<data>` (or `m<digits>` alone, a link cut short): the version and the data.
fn model_head(part: &str) -> Option<(&str, &str)> {
    let rest = part.strip_prefix('m')?;
    let digits = rest.len() - rest.trim_start_matches(|c: char| c.is_ascii_digit()).len();
    if digits == 0 {
        return None;
    }
    let (version, after) = rest.split_at(digits);
    match after.strip_prefix('.') {
        Some(data) => Some((version, data)),
        None if after.is_empty() => Some((version, "")),
        None => None,
    }
}

fn open_example(slug: &str) -> Result<LinkModel, ShareError> {
    if slug.is_empty() {
        return Err(damaged("it names no built-in model after \"example=\""));
    }
    let Some(entry) = catalog::get(slug) else {
        return Err(ShareError::UnknownExample(shorten(slug)));
    };
    let (file, model) = Model::from_json(entry.json).map_err(ShareError::Invalid)?;
    Ok(LinkModel {
        file,
        model,
        example: Some(entry.slug),
    })
}

fn open_data(version: &str, data: &str) -> Result<LinkModel, ShareError> {
    match version.parse::<u64>() {
        Ok(LINK_VERSION) => {}
        Ok(0) => return Err(damaged("its version is m0, which no DamperLab writes")),
        // More digits than a u64 holds is a version from far ahead, too.
        _ => {
            return Err(ShareError::Newer {
                what: "link",
                version: version.parse().unwrap_or(u64::MAX),
                reads: LINK_VERSION,
            });
        }
    }
    if data.is_empty() {
        return Err(damaged(
            "it has no model data after \"m1.\" (it may have been cut short)",
        ));
    }
    let bytes = BASE64
        .decode(data)
        .map_err(|e| damaged(base64_problem(&e, data)))?;
    let json = miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(&bytes, MAX_INFLATED_BYTES)
        .map_err(|e| damaged(inflate_problem(e.status)))?;
    let value: serde_json::Value = serde_json::from_slice(&json).map_err(|e| {
        damaged(format!(
            "it unpacks to something that is not a model ({})",
            strip_position(&e)
        ))
    })?;
    if let Some(e) = crate::model::file::duplicate_key(&json) {
        return Err(ShareError::Invalid(e));
    }
    // A model format from a newer DamperLab is said as such, before the reader refuses it.
    if let Some(v) = value.get("version").and_then(serde_json::Value::as_u64)
        && v > crate::model::file::VERSION
    {
        return Err(ShareError::Newer {
            what: "model format",
            version: v,
            reads: crate::model::file::VERSION,
        });
    }
    let file = ModelFile::from_value(&value).map_err(ShareError::Invalid)?;
    let model = Model::check(&file).map_err(ShareError::Invalid)?;
    Ok(LinkModel {
        file,
        model,
        example: None,
    })
}

fn base64_problem(e: &base64::DecodeError, data: &str) -> String {
    match e {
        base64::DecodeError::InvalidByte(offset, byte) => {
            let what = data
                .get(*offset..)
                .and_then(|s| s.chars().next())
                .map(crate::model::check::quoted_char)
                .unwrap_or_else(|| format!("byte {byte:#04x}"));
            format!(
                "it contains {what} at character {} of its data, which a DamperLab link never has",
                offset + 1
            )
        }
        base64::DecodeError::InvalidLength(_) | base64::DecodeError::InvalidLastSymbol { .. } => {
            "its data ends in the middle of a character (it may have been cut short)".to_owned()
        }
        base64::DecodeError::InvalidPadding => "its data ends in stray '=' signs".to_owned(),
    }
}

fn inflate_problem(status: TINFLStatus) -> String {
    match status {
        TINFLStatus::HasMoreOutput => format!(
            "it unpacks to more than {} MiB, more than any model needs",
            MAX_INFLATED_BYTES >> 20
        ),
        TINFLStatus::FailedCannotMakeProgress | TINFLStatus::NeedsMoreInput => {
            "its data stops before the end (it may have been cut short)".to_owned()
        }
        TINFLStatus::Adler32Mismatch => {
            "its data does not match its checksum (a character was changed or lost)".to_owned()
        }
        _ => "its data is not a compressed DamperLab model (a character was changed or lost)"
            .to_owned(),
    }
}

/// serde_json's message without " at line 1 column N" (a link has no lines to point at).
fn strip_position(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(cut) => text[..cut].to_owned(),
        None => text,
    }
}

/// A value from a link, cut to 40 characters for a message.
fn shorten(value: &str) -> String {
    if value.chars().count() > 40 {
        let cut: String = value.chars().take(37).collect();
        format!("{cut}…")
    } else {
        value.to_owned()
    }
}

fn read_setting(view: &mut LinkView, key: &str, value: &str) -> Result<(), ShareError> {
    let bad = |expected: &str| {
        damaged(format!(
            "{key} must be {expected}, got \"{}\"",
            shorten(value)
        ))
    };
    match key {
        "mode" => {
            view.mode = value
                .parse::<usize>()
                .ok()
                .filter(|m| (1..=MAX_MODE).contains(m))
                .ok_or_else(|| bad(&format!("a mode number from 1 to {MAX_MODE}")))?;
        }
        "anim" => {
            view.animation = match value {
                "mode" => Animation::Mode,
                "forced" => Animation::Forced,
                _ => return Err(bad("\"mode\" or \"forced\"")),
            }
        }
        "hz" => {
            let max = crate::model::check::MAX_FREQUENCY_HZ;
            view.excitation_hz = Some(
                value
                    .parse::<f64>()
                    .ok()
                    .filter(|f| f.is_finite() && (0.0..=max).contains(f))
                    .ok_or_else(|| bad(&format!("a frequency from 0 to {max:e} Hz")))?,
            );
        }
        "q" => {
            view.quantity = match value {
                "disp" => Quantity::Displacement,
                "vel" => Quantity::Velocity,
                "acc" => Quantity::Acceleration,
                _ => return Err(bad("\"disp\", \"vel\" or \"acc\"")),
            }
        }
        "scale" => {
            view.log_scale = match value {
                "log" => true,
                "linear" => false,
                _ => return Err(bad("\"log\" or \"linear\"")),
            }
        }
        "hide" => {
            let max = crate::model::check::MAX_OUTPUTS;
            let mut hidden = Vec::new();
            for item in value.split(',').filter(|s| !s.is_empty()) {
                let i = item
                    .parse::<usize>()
                    .ok()
                    .filter(|&i| i < max)
                    .ok_or_else(|| bad(&format!("output indices from 0 to {}", max - 1)))?;
                if !hidden.contains(&i) {
                    hidden.push(i);
                }
            }
            view.hidden = hidden;
        }
        // A setting of a newer DamperLab: opening the model matters more.
        _ => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_heads() {
        assert_eq!(model_head("m1.abc"), Some(("1", "abc")));
        assert_eq!(model_head("m12"), Some(("12", "")));
        assert_eq!(model_head("mode=2"), None);
        assert_eq!(model_head("m"), None);
        assert_eq!(model_head("m1x"), None);
    }

    #[test]
    fn numbers_read_back_bit_exact() {
        for x in [
            0.0, -0.0, 1.0, 12.5, 0.1, 1e-4, 9.99e-5, 1e-300, 5e-324, 1e15, 123456.789,
        ] {
            let text = number(x);
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{text}"
            );
        }
        assert_eq!(number(12.5), "12.5");
        assert_eq!(number(1e-7), "1e-7");
    }
}
