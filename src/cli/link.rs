//! `damperlab link`: the share link of a model file, as the page's "Share" makes it — the
//! short `#example=…` for an unchanged built-in model, else the full `#m1.…` — with its
//! length and QR code, so that an instructor can put links and codes in course material.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::{Failure, FileArgs, load, to_json};
use crate::share::{self, LinkView, qr};

#[derive(Args, Debug)]
pub(super) struct LinkArgs {
    #[command(flatten)]
    file: FileArgs,
    /// The page's address, put before the fragment (e.g. https://example.org/damperlab/).
    #[arg(long, value_name = "URL", default_value = "")]
    base: String,
    /// The full link even for an unchanged built-in model.
    #[arg(long)]
    full: bool,
    /// Write the link's QR code to this SVG file.
    #[arg(long, value_name = "OUT.svg")]
    qr: Option<PathBuf>,
}

/// `damperlab link FILE [--base URL] [--full] [--qr OUT.svg] [--json]`.
pub(super) fn run(args: &LinkArgs) -> Result<String, Failure> {
    let (file, _) = load(&args.file)?;
    let view = LinkView::default();
    let fragment = if args.full {
        share::full_link(&file, &view)
    } else {
        share::link(&file, &view)
    };
    let url = format!("{}{fragment}", args.base);
    let length = url.chars().count();
    let symbol = qr::encode(&url);
    if let (Some(path), Ok(symbol)) = (&args.qr, &symbol) {
        std::fs::write(path, qr::svg(symbol))
            .map_err(|e| Failure::usage(format!("cannot write {}: {e}", path.display())))?;
    }
    let kind = if fragment.starts_with("#example=") {
        "example"
    } else {
        "full"
    };
    if args.file.json {
        let qr = symbol.as_ref().ok().map(
            |s| json!({"version": s.version, "ecc": s.ecc.name(), "too_dense": s.too_dense()}),
        );
        return Ok(to_json(&json!({
            "link": url,
            "kind": kind,
            "length": length,
            "too_long_for_chat": length > share::CHAT_LIMIT,
            "qr": qr,
        })));
    }
    let mut text = format!("{url}\n{kind} link, {length} characters");
    if length > share::CHAT_LIMIT {
        text += &format!(
            " (over {}: too long for a chat message; share the file instead)",
            share::CHAT_LIMIT
        );
    }
    text.push('\n');
    match &symbol {
        Ok(s) => {
            text += &format!(
                "QR code: version {} ({} modules a side), error correction {}{}\n",
                s.version,
                s.size,
                s.ecc.name(),
                if s.too_dense() {
                    "; too dense to scan from the back of a lecture hall"
                } else {
                    ""
                }
            );
            if let Some(path) = &args.qr {
                text += &format!("wrote the QR code to {}\n", path.display());
            }
        }
        Err(e) => text += &format!("no QR code: {e}\n"),
    }
    Ok(text)
}
