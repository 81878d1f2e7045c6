//! `ModelError`: everything that can be wrong with a model file, said so that the student who
//! wrote it can find and fix it.
//!
//! Every problem is an [`Issue`] that names where it is (`springs[2] ("coil")`, and the field
//! when there is one) and what is wrong (`body "tmd2" does not exist`). Checks collect all the
//! issues they find, so an instructor editing a file sees every mistake in one pass.

use std::fmt;

/// The list a model element lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Collection {
    Bodies,
    Springs,
    Dashpots,
    Loads,
    Outputs,
}

impl Collection {
    /// The list's name in the file.
    pub fn key(self) -> &'static str {
        match self {
            Collection::Bodies => "bodies",
            Collection::Springs => "springs",
            Collection::Dashpots => "dampers",
            Collection::Loads => "loads",
            Collection::Outputs => "analysis.outputs",
        }
    }
}

/// Where in the model a problem is.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Location {
    /// The element: its list, index and id (when it has a readable one).
    pub element: Option<(Collection, usize, Option<String>)>,
    /// A top-level section when the problem is not in an element (`"rayleigh"`, `"analysis"`).
    pub section: Option<&'static str>,
    /// The field inside the element or section, as named in the file.
    pub field: Option<String>,
    /// JSON syntax errors: line and column (1-based).
    pub line_column: Option<(usize, usize)>,
}

/// One thing wrong with a model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Issue {
    pub location: Location,
    /// What is wrong, in words that name the field (`mass must be > 0, got -1`).
    pub message: String,
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let loc = &self.location;
        if let Some((line, column)) = loc.line_column {
            return write!(f, "line {line}, column {column}: {}", self.message);
        }
        match (&loc.element, loc.section) {
            (Some((collection, index, Some(id))), _) => {
                // The id as a reader can see it: a line break or an escape sequence in it
                // would forge a line of the message or reach the terminal, and a long one
                // would fill the screen.
                let mut shown: String = id.chars().take(40).map(super::check::printable).collect();
                if id.chars().nth(40).is_some() {
                    shown.push('…');
                }
                write!(
                    f,
                    "{}[{index}] (\"{shown}\"): {}",
                    collection.key(),
                    self.message
                )
            }
            (Some((collection, index, None)), _) => {
                write!(f, "{}[{index}]: {}", collection.key(), self.message)
            }
            (None, Some(section)) => write!(f, "{section}: {}", self.message),
            (None, None) => write!(f, "{}", self.message),
        }
    }
}

/// A model that cannot be used, with the issues found (at most [`MAX_LISTED`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    pub issues: Vec<Issue>,
    /// How many more problems were found beyond those listed.
    pub more: usize,
}

impl ModelError {
    pub fn single(location: Location, message: impl Into<String>) -> Self {
        ModelError {
            issues: vec![Issue {
                location,
                message: message.into(),
            }],
            more: 0,
        }
    }

    /// How many problems were found, listed or not.
    pub fn count(&self) -> usize {
        self.issues.len() + self.more
    }

    /// The first issue, for a one-line message next to an edited field.
    pub fn first(&self) -> &Issue {
        &self.issues[0]
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, issue) in self.issues.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{issue}")?;
        }
        if self.more > 0 {
            write!(
                f,
                "\nand {} more problems (the first {MAX_LISTED} are listed)",
                self.more
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for ModelError {}

/// At most this many problems are listed; the rest are counted. (A 1.4 KB share link can
/// inflate to a million empty bodies, each with its missing fields: a student needs the first
/// screenful, not 263 MB of messages.)
pub const MAX_LISTED: usize = 100;

/// Collects issues while a model is read or checked.
#[derive(Debug, Default)]
pub(crate) struct Issues {
    list: Vec<Issue>,
    /// Problems found beyond [`MAX_LISTED`].
    more: usize,
}

impl Issues {
    pub fn push(&mut self, location: Location, message: impl Into<String>) {
        if self.list.len() < MAX_LISTED {
            self.list.push(Issue {
                location,
                message: message.into(),
            });
        } else {
            self.more += 1;
        }
    }

    /// How many problems were found (listed or not).
    pub fn count(&self) -> usize {
        self.list.len() + self.more
    }

    pub fn into_result<T>(self, value: T) -> Result<T, ModelError> {
        if self.list.is_empty() {
            Ok(value)
        } else {
            Err(ModelError {
                issues: self.list,
                more: self.more,
            })
        }
    }
}

impl Location {
    pub fn element(collection: Collection, index: usize, id: Option<&str>) -> Self {
        Location {
            element: Some((collection, index, id.map(str::to_owned))),
            ..Location::default()
        }
    }

    pub fn section(section: &'static str) -> Self {
        Location {
            section: Some(section),
            ..Location::default()
        }
    }

    pub fn with_field(&self, field: impl Into<String>) -> Self {
        Location {
            field: Some(field.into()),
            ..self.clone()
        }
    }
}
