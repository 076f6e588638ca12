//! Maps a byte offset inside a YAML string, as parsed, back to the line and column of
//! the character that produced it in the file.
//!
//! An `expression` block's formula is a YAML string; its syntax errors carry a byte
//! range of the parsed string. To point the caret at the offending character we walk
//! the scalar's source text from its first character (located by [`crate::locate`])
//! and decode it as YAML would, counting decoded bytes, until the offset is reached.
//! The decoding covers what formulas are written in: plain scalars, single- and
//! double-quoted strings (escapes, `''`), and literal (`|`) and folded (`>`) block
//! scalars, each possibly over several lines. A style it cannot follow (a tag, an
//! anchor) falls back to the scalar's first character, never a wrong line.

use crate::locate::Pos;

/// The position of the character that produced byte `offset` of the scalar that starts
/// at `start` in `text`. Offsets past the end give the position just after the scalar.
pub fn position_in_scalar(text: &str, start: Pos, offset: usize) -> Pos {
    let lines: Vec<&str> = text.lines().collect();
    let Some(first) = lines.get(start.line.saturating_sub(1)) else {
        return start;
    };
    let head: Vec<char> = first.chars().skip(start.col.saturating_sub(1)).collect();
    match head.first() {
        Some('"') => quoted(&lines, start, offset, '"'),
        Some('\'') => quoted(&lines, start, offset, '\''),
        Some('|' | '>') => block(&lines, start, offset),
        Some('&' | '!' | '*') | None => start,
        Some(_) => plain(&lines, start, offset),
    }
}

/// A cursor over the file's characters from a position, line by line.
struct Cursor<'a> {
    lines: &'a [&'a str],
    line: usize,
    chars: Vec<char>,
    col: usize,
}

impl<'a> Cursor<'a> {
    fn new(lines: &'a [&'a str], pos: Pos) -> Self {
        let line = pos.line.saturating_sub(1);
        Cursor {
            lines,
            line,
            chars: lines.get(line).map_or(Vec::new(), |l| l.chars().collect()),
            col: pos.col.saturating_sub(1),
        }
    }

    fn pos(&self) -> Pos {
        Pos {
            line: self.line + 1,
            col: self.col + 1,
        }
    }

    fn peek(&self) -> Option<char> {
        self.chars.get(self.col).copied()
    }

    fn peek2(&self) -> Option<char> {
        self.chars.get(self.col + 1).copied()
    }

    fn at_eol(&self) -> bool {
        self.col >= self.chars.len()
    }

    /// Moves to the first non-blank character of the next line; false at the file end.
    fn next_line(&mut self) -> bool {
        if self.line + 1 >= self.lines.len() {
            return false;
        }
        self.line += 1;
        self.chars = self.lines[self.line].chars().collect();
        self.col = self
            .chars
            .iter()
            .position(|c| !c.is_whitespace())
            .unwrap_or(self.chars.len());
        true
    }
}

fn plain(lines: &[&str], start: Pos, offset: usize) -> Pos {
    let mut c = Cursor::new(lines, start);
    let mut decoded = 0usize;
    loop {
        if c.at_eol() {
            // A plain scalar folds a line break into one space.
            let end = c.pos();
            if !c.next_line() || c.at_eol() {
                return end;
            }
            decoded += 1;
            if decoded > offset {
                return c.pos();
            }
            continue;
        }
        let ch = c.peek().unwrap_or(' ');
        if decoded >= offset {
            return c.pos();
        }
        decoded += ch.len_utf8();
        c.col += 1;
    }
}

fn quoted(lines: &[&str], start: Pos, offset: usize, quote: char) -> Pos {
    let mut c = Cursor::new(lines, start);
    c.col += 1; // the opening quote
    let mut decoded = 0usize;
    loop {
        if c.at_eol() {
            let end = c.pos();
            if !c.next_line() {
                return end;
            }
            decoded += 1; // a folded line break
            if decoded > offset {
                return c.pos();
            }
            continue;
        }
        let ch = c.peek().unwrap_or(quote);
        if ch == quote && !(quote == '\'' && c.peek2() == Some('\'')) {
            return c.pos();
        }
        if decoded >= offset {
            return c.pos();
        }
        let (source_chars, decoded_len) = match (quote, ch) {
            ('\'', '\'') => (2, 1),
            ('"', '\\') => escape_len(c.peek2()),
            _ => (1, ch.len_utf8()),
        };
        decoded += decoded_len;
        c.col += source_chars;
    }
}

/// Source characters and decoded bytes of a double-quoted escape `\X...`.
fn escape_len(next: Option<char>) -> (usize, usize) {
    match next {
        Some('x') => (4, 1),
        Some('u') => (6, 1),
        Some('U') => (10, 1),
        _ => (2, 1),
    }
}

fn block(lines: &[&str], start: Pos, offset: usize) -> Pos {
    let header = start.line.saturating_sub(1);
    // The content's indentation is that of its first non-empty line.
    let Some((first, indent)) = lines
        .iter()
        .enumerate()
        .skip(header + 1)
        .find_map(|(i, l)| {
            let n = l.chars().take_while(|c| *c == ' ').count();
            (n < l.chars().count()).then_some((i, n))
        })
    else {
        return start;
    };
    let mut decoded = 0usize;
    for (i, l) in lines.iter().enumerate().skip(first) {
        let chars: Vec<char> = l.chars().collect();
        let blank = chars.iter().all(|c| *c == ' ');
        if !blank && chars.iter().take_while(|c| **c == ' ').count() < indent {
            break; // the block ended
        }
        for (j, ch) in chars.iter().enumerate().skip(indent) {
            if decoded >= offset {
                return Pos {
                    line: i + 1,
                    col: j + 1,
                };
            }
            decoded += ch.len_utf8();
        }
        // `|` keeps the line break; `>` folds it into a space: one byte either way.
        decoded += 1;
        if decoded > offset {
            return Pos {
                line: i + 1,
                col: chars.len().max(indent) + 1,
            };
        }
    }
    start
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Finds `needle` in the decoded `value`, then checks that the mapped position in
    /// `text` holds the needle's first character.
    fn check(text: &str, start: Pos, value: &str, needle: &str) {
        let off = value.find(needle).unwrap();
        let p = position_in_scalar(text, start, off);
        let line: Vec<char> = text.lines().nth(p.line - 1).unwrap().chars().collect();
        assert_eq!(
            line[p.col - 1],
            needle.chars().next().unwrap(),
            "{needle:?} in {text:?} -> {p:?}"
        );
    }

    #[test]
    fn plain_single_and_multi_line() {
        let t = "outputs: { u: kp*e - sinn(v) }\n";
        check(t, Pos { line: 1, col: 15 }, "kp*e - sinn(v)", "sinn");
        let t = "u: kp*e -\n   sinn(v)\n";
        check(t, Pos { line: 1, col: 4 }, "kp*e - sinn(v)", "sinn");
    }

    #[test]
    fn double_quoted_with_escapes() {
        let t = "u: \"a\\tb + sinn(v)\"\n";
        let v = "a\tb + sinn(v)";
        check(t, Pos { line: 1, col: 4 }, v, "sinn");
        check(t, Pos { line: 1, col: 4 }, v, "a");
    }

    #[test]
    fn single_quoted_with_doubled_quotes() {
        let t = "u: 'it''s + sinn(v)'\n";
        check(t, Pos { line: 1, col: 4 }, "it's + sinn(v)", "sinn");
    }

    #[test]
    fn literal_and_folded_blocks() {
        let t = "u: |\n  kp*e\n  - sinn(v)\nnext: 1\n";
        check(t, Pos { line: 1, col: 4 }, "kp*e\n- sinn(v)\n", "sinn");
        let t = "u: >\n    kp*e\n    - sinn(v)\n";
        check(t, Pos { line: 1, col: 4 }, "kp*e - sinn(v)\n", "sinn");
    }

    #[test]
    fn offsets_past_the_end_stay_on_the_scalar() {
        let t = "u: \"kp*(e\"\n";
        let p = position_in_scalar(t, Pos { line: 1, col: 4 }, 99);
        assert_eq!(p, Pos { line: 1, col: 10 });
        let p = position_in_scalar(t, Pos { line: 7, col: 1 }, 3);
        assert_eq!(p, Pos { line: 7, col: 1 });
    }
}
