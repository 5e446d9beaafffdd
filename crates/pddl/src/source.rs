//! Source text with a name, and byte spans that resolve to line and column.

/// A byte range in one [`Source`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The span from `a`'s start to `b`'s end.
    pub fn join(a: Span, b: Span) -> Span {
        Span { start: a.start.min(b.start), end: a.end.max(b.end) }
    }
}

/// One PDDL file (or string) and the offsets of its lines, so errors can say where.
#[derive(Debug, Clone)]
pub struct Source {
    /// How errors name this text, e.g. `domain.pddl`.
    pub name: String,
    /// The text itself.
    pub text: String,
    line_starts: Vec<usize>,
}

impl Source {
    /// Wraps `text`, named `name` in errors.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Source {
        let text = text.into();
        // Lines end with `\n`, `\r\n` or a lone `\r`.
        let bytes = text.as_bytes();
        let mut line_starts = vec![0];
        line_starts.extend((0..bytes.len()).filter_map(|i| match bytes[i] {
            b'\n' => Some(i + 1),
            b'\r' if bytes.get(i + 1) != Some(&b'\n') => Some(i + 1),
            _ => None,
        }));
        Source { name: name.into(), text, line_starts }
    }

    /// 1-based line and column (in characters) of byte `offset`.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset) - 1;
        let start = self.line_starts[line];
        let column = self.text.get(start..offset).map_or(offset - start, |s| s.chars().count());
        (line + 1, column + 1)
    }

    /// The text of 1-based `line`, without its newline.
    pub fn line_text(&self, line: usize) -> &str {
        let Some(&start) = self.line_starts.get(line.wrapping_sub(1)) else { return "" };
        let end = self.line_starts.get(line).map_or(self.text.len(), |&e| e - 1);
        self.text.get(start..end).unwrap_or("").trim_end_matches('\r')
    }

    /// The text under `span`.
    pub fn slice(&self, span: Span) -> &str {
        self.text.get(span.start..span.end).unwrap_or("")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based() {
        let s = Source::new("t", "ab\ncd\n\nxyz");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(4), (2, 2));
        assert_eq!(s.line_col(7), (4, 1));
        assert_eq!(s.line_text(2), "cd");
        assert_eq!(s.line_text(4), "xyz");
        assert_eq!(s.line_text(9), "");
    }

    #[test]
    fn lines_may_end_with_a_lone_carriage_return() {
        let s = Source::new("t", "ab\rcd\r\nxyz");
        assert_eq!(s.line_col(3), (2, 1));
        assert_eq!(s.line_col(7), (3, 1));
        assert_eq!((s.line_text(1), s.line_text(2), s.line_text(3)), ("ab", "cd", "xyz"));
    }
}
