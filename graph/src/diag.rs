//! Diagnostics: `file:line:col: error: ...` with the source line, a caret, the valid
//! choices and a did-you-mean.

use std::fmt;

use ferrolink_blocks::params::PathSeg;

use crate::locate::{locate_nearest, Pos};
use crate::source::{FileId, Sources};

/// One error, located in a file or on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// `file:line:col`, or `--set ARG` for an override.
    pub location: String,
    /// The file shown (or `<command line>`).
    pub file: String,
    /// Position in that file (1-based; column 1 for the command line).
    pub pos: Pos,
    /// The source line the error points into, if any.
    pub line_text: Option<String>,
    /// Number of characters the caret underlines.
    pub span: usize,
    /// What is wrong.
    pub message: String,
    /// Extra lines: `help: ...` and `note: ...`.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// An error at `pos` in `file`.
    pub fn at_pos(sources: &Sources, file: FileId, pos: Pos, message: impl Into<String>) -> Self {
        let f = sources.get(file);
        let line_text = f
            .text
            .lines()
            .nth(pos.line.saturating_sub(1))
            .map(str::to_string);
        let span = line_text.as_deref().map_or(1, |l| token_len(l, pos.col));
        Diagnostic {
            location: format!("{}:{}:{}", f.display, pos.line, pos.col),
            file: f.display.clone(),
            pos,
            line_text,
            span,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    /// An error at the YAML node `path` of `file` (its key when `key` is set); when the
    /// path does not exist (a default value), at its nearest existing ancestor.
    pub fn at(
        sources: &Sources,
        file: FileId,
        path: &[PathSeg],
        key: bool,
        message: impl Into<String>,
    ) -> Self {
        let pos = locate_nearest(&sources.get(file).text, path, key);
        Self::at_pos(sources, file, pos, message)
    }

    /// An error about bytes `span` of the string value at `path` (a formula's syntax
    /// error): the caret points at the offending characters inside the string.
    pub fn in_string(
        sources: &Sources,
        file: FileId,
        path: &[PathSeg],
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Self {
        let text = &sources.get(file).text;
        let Some(start) = crate::locate::locate(text, path, false) else {
            return Self::at(sources, file, path, false, message);
        };
        let at = crate::locate_in_string::position_in_scalar(text, start, span.start);
        let end = crate::locate_in_string::position_in_scalar(text, start, span.end);
        let mut d = Self::at_pos(sources, file, at, message);
        d.span = if end.line == at.line && end.col > at.col {
            end.col - at.col
        } else {
            1
        };
        d
    }

    /// An error in a `--set` argument.
    pub fn on_command_line(arg: &str, message: impl Into<String>) -> Self {
        Diagnostic {
            location: format!("--set {arg}"),
            file: "<command line>".into(),
            pos: Pos { line: 1, col: 1 },
            line_text: None,
            span: 0,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    /// An error about a file as a whole (cannot be read, ...).
    pub fn in_file(file: &str, message: impl Into<String>) -> Self {
        Diagnostic {
            location: file.to_string(),
            file: file.to_string(),
            pos: Pos { line: 1, col: 1 },
            line_text: None,
            span: 0,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    /// Moves the caret `by` characters right, onto a token inside the located scalar,
    /// and sets its width.
    pub fn shift(mut self, by: usize, span: usize) -> Self {
        self.pos.col += by;
        self.span = span.max(1);
        let file_part = self
            .location
            .rsplitn(3, ':')
            .nth(2)
            .unwrap_or(&self.file)
            .to_string();
        self.location = format!("{}:{}:{}", file_part, self.pos.line, self.pos.col);
        self
    }

    /// Adds a `help:` line.
    pub fn help(mut self, text: impl Into<String>) -> Self {
        self.notes.push(format!("help: {}", text.into()));
        self
    }

    /// Adds a `note:` line.
    pub fn note(mut self, text: impl Into<String>) -> Self {
        self.notes.push(format!("note: {}", text.into()));
        self
    }

    /// Adds a `note:` line when `cond` holds.
    pub fn note_if(self, cond: bool, text: impl Into<String>) -> Self {
        if cond {
            self.note(text)
        } else {
            self
        }
    }

    /// Adds a `note:` line when there is one.
    pub fn note_if_some(self, text: Option<String>) -> Self {
        match text {
            Some(t) => self.note(t),
            None => self,
        }
    }

    /// Adds `help: did you mean ...?` when a candidate is close to `name`.
    pub fn suggest<'a>(self, name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Self {
        match did_you_mean(name, candidates) {
            Some(s) => self.help(format!("did you mean `{s}`?")),
            None => self,
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}: error: {}", self.location, self.message)?;
        if let Some(line) = &self.line_text {
            let num = self.pos.line.to_string();
            let pad = " ".repeat(num.len());
            writeln!(f, "{pad} |")?;
            writeln!(f, "{num} | {line}")?;
            let lead: String = line
                .chars()
                .take(self.pos.col.saturating_sub(1))
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            writeln!(f, "{pad} | {lead}{}", "^".repeat(self.span.max(1)))?;
        }
        for n in &self.notes {
            writeln!(f, "  = {n}")?;
        }
        Ok(())
    }
}

/// All errors of a pass (or of a compile), in source order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Diagnostics(pub Vec<Diagnostic>);

impl Diagnostics {
    /// Sorts by file, line, column (stable for equal positions).
    pub fn sorted(mut self) -> Self {
        self.0
            .sort_by(|a, b| (a.file.as_str(), a.pos).cmp(&(b.file.as_str(), b.pos)));
        self
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for d in &self.0 {
            writeln!(f, "{d}")?;
        }
        let n = self.0.len();
        write!(f, "{n} error{}", if n == 1 { "" } else { "s" })
    }
}

impl std::error::Error for Diagnostics {}

impl From<Diagnostic> for Diagnostics {
    fn from(d: Diagnostic) -> Self {
        Diagnostics(vec![d])
    }
}

pub use ferrolink_blocks::suggest::did_you_mean;

/// `` `a`, `b` or `c` `` for messages.
pub fn one_of<S: AsRef<str>>(items: &[S]) -> String {
    let quoted: Vec<String> = items.iter().map(|s| format!("`{}`", s.as_ref())).collect();
    match quoted.len() {
        0 => "none".into(),
        1 => quoted[0].clone(),
        n => format!("{} or {}", quoted[..n - 1].join(", "), quoted[n - 1]),
    }
}

/// Length of the token starting at 1-based column `col` of `line`: a quoted scalar up
/// to its closing quote, a flow collection to the end of the line, else a plain scalar up
/// to the next `,`, `}`, `]` or comment.
fn token_len(line: &str, col: usize) -> usize {
    let rest: String = line.chars().skip(col.saturating_sub(1)).collect();
    let rest = rest.trim_end();
    let n = match rest.chars().next() {
        None => 1,
        Some(q @ ('"' | '\'')) => rest[1..].find(q).map_or(rest.len(), |p| p + 2),
        Some('{' | '[') => rest.chars().count(),
        Some(_) => {
            // A plain scalar ends at a flow separator, a comment, or `: ` after a key;
            // a `]` closing a `[` of the scalar itself (`quad.pos[0]`) is part of it.
            let mut depth = 0usize;
            let close = rest.char_indices().find_map(|(i, c)| match c {
                '[' => {
                    depth += 1;
                    None
                }
                ']' if depth > 0 => {
                    depth -= 1;
                    None
                }
                ']' => Some(i),
                _ => None,
            });
            let end = [
                rest.find([',', '}', '#']),
                close,
                rest.find(": "),
                rest.strip_suffix(':').map(str::len),
            ]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(rest.len());
            rest[..end].trim_end().chars().count()
        }
    };
    n.max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_catch_typos_only() {
        assert_eq!(did_you_mean("gian", ["gain", "sum", "sine"]), Some("gain"));
        assert_eq!(
            did_you_mean("integrater", ["integrator", "gain"]),
            Some("integrator")
        );
        assert_eq!(did_you_mean("quadrotor", ["gain", "sum"]), None);
        assert_eq!(one_of(&["a", "b", "c"]), "`a`, `b` or `c`");
    }

    #[test]
    fn renders_like_a_compiler() {
        let mut s = Sources::new();
        let f = s.add(
            "d.yaml".as_ref(),
            "d.yaml".into(),
            "blocks:\n  - id: a\n    kind: gian\n".into(),
        );
        let d = Diagnostic::at_pos(&s, f, Pos { line: 3, col: 11 }, "unknown kind `gian`")
            .help("did you mean `gain`?");
        let text = d.to_string();
        assert!(
            text.starts_with("d.yaml:3:11: error: unknown kind `gian`\n"),
            "{text}"
        );
        assert!(
            text.contains("3 |     kind: gian\n  |           ^^^^\n"),
            "{text}"
        );
        assert!(text.contains("= help: did you mean `gain`?"), "{text}");
    }

    #[test]
    fn a_caret_covers_an_element_selection_but_not_a_closing_flow_bracket() {
        assert_eq!(token_len("  position: quad.pos[0..2]", 13), 14);
        assert_eq!(token_len("  signals: [a.y, b.y]", 18), 3);
        assert_eq!(token_len("  x: [q.y[1]]", 7), 6);
    }
}
