//! Text escaped for the formats the tools write. Each format only names what its special
//! characters become; one loop does the rest, so the formats cannot drift apart in how
//! they walk a string.

/// `s` with every character for which `map` names a replacement replaced by it (an empty
/// replacement drops the character); every other character kept.
fn replacing(s: &str, map: impl Fn(char) -> Option<&'static str>) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match map(c) {
            Some(r) => out.push_str(r),
            None => out.push(c),
        }
    }
    out
}

/// The XML entity of `c`, if it is one of XML's special characters.
fn xml_entity(c: char) -> Option<&'static str> {
    match c {
        '&' => Some("&amp;"),
        '<' => Some("&lt;"),
        '>' => Some("&gt;"),
        '"' => Some("&quot;"),
        _ => None,
    }
}

/// `s` with the XML special characters escaped: safe in SVG text and double-quoted
/// attributes.
pub fn xml(s: &str) -> String {
    replacing(s, xml_entity)
}

/// `s` safe inside HTML elements and single- or double-quoted attributes: [`xml`] and `'`.
pub fn html(s: &str) -> String {
    replacing(s, |c| match c {
        '\'' => Some("&#39;"),
        c => xml_entity(c),
    })
}

/// `s` as the inside of a DOT double-quoted string (a newline becomes `\n`, a carriage
/// return is dropped).
pub fn dot(s: &str) -> String {
    replacing(s, |c| match c {
        '\\' => Some("\\\\"),
        '"' => Some("\\\""),
        '\n' => Some("\\n"),
        '\r' => Some(""),
        _ => None,
    })
}

/// `s` as the inside of a Mermaid double-quoted label (entity codes for `"`, `<`, `#`;
/// a newline becomes `<br/>`, a carriage return is dropped).
pub fn mermaid(s: &str) -> String {
    replacing(s, |c| match c {
        '"' => Some("#quot;"),
        '#' => Some("#35;"),
        '<' => Some("#lt;"),
        '\n' => Some("<br/>"),
        '\r' => Some(""),
        _ => None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_escapes_markup_and_double_quotes_only() {
        assert_eq!(xml("<a & \"b\" 'c'>"), "&lt;a &amp; &quot;b&quot; 'c'&gt;");
    }

    #[test]
    fn html_also_escapes_single_quotes() {
        assert_eq!(
            html("<a & \"b\" 'c'>"),
            "&lt;a &amp; &quot;b&quot; &#39;c&#39;&gt;"
        );
    }

    #[test]
    fn dot_labels_are_escaped() {
        assert_eq!(dot("a \"b\" \\ c\r\nd"), "a \\\"b\\\" \\\\ c\\nd");
    }

    #[test]
    fn mermaid_labels_are_escaped() {
        assert_eq!(
            mermaid("a \"b\" <c> #1\r\nd"),
            "a #quot;b#quot; #lt;c> #35;1<br/>d"
        );
    }
}
