//! Writing containers back: an original container's layout (each entry with the comments that
//! belong to it), rebuilt from kept and new entries.

use std::ops::Range;

use crate::preset::ron_tree::{Kind, Node};

/// Lines are kept to this many columns where they can be.
pub(super) const WIDTH: usize = 100;

/// One entry of an original container and the text around it that goes with it.
struct Chunk {
    /// From the end of the previous entry's chunk to the entry: line breaks, indentation and
    /// the comments on the lines above it.
    prefix: Range<usize>,
    /// Whether a comma follows the entry.
    comma: bool,
    /// After the entry (and its comma): a comment that starts on the same line, with the
    /// spaces before it; empty without one.
    after: Range<usize>,
}

/// What goes into a rebuilt container, in order.
pub(super) enum Out {
    /// The original entry with this index, its text now `body` (from its name on).
    Keep(usize, String),
    /// A new entry.
    New(String),
}

/// The layout of an original container: its chunks and the text before its closing delimiter.
pub(super) struct Layout<'a> {
    src: &'a str,
    head: Range<usize>,
    chunks: Vec<Chunk>,
    tail: Range<usize>,
    close: usize,
    /// Entries on lines of their own (the first entry is on a new line).
    multiline: bool,
    /// The indentation of a new entry's line, for a multiline container.
    indent: String,
    /// The indentation of the line the container starts on.
    line_indent: String,
    /// Laid out anew on lines of their own (an inline list grown too wide).
    reflow: bool,
    /// The column just inside the opening delimiter.
    col: usize,
}

/// The column (in characters) of byte `at` of `src`.
pub(super) fn column(src: &str, at: usize) -> usize {
    src[..at]
        .rsplit('\n')
        .next()
        .map_or(0, |l| l.chars().count())
}

/// The end of a comment starting at `at`, if one does.
fn comment_end(s: &[u8], at: usize) -> Option<usize> {
    if s[at..].starts_with(b"//") {
        return Some(
            s[at..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(s.len(), |n| at + n),
        );
    }
    if !s[at..].starts_with(b"/*") {
        return None;
    }
    let (mut i, mut depth) = (at, 0);
    while i < s.len() {
        if s[i..].starts_with(b"/*") {
            depth += 1;
            i += 2;
        } else if s[i..].starts_with(b"*/") {
            depth -= 1;
            i += 2;
            if depth == 0 {
                return Some(i);
            }
        } else {
            i += 1;
        }
    }
    Some(s.len())
}

impl<'a> Layout<'a> {
    /// The layout of container `node` of `src` (`None` for a scalar).
    pub fn of(src: &'a str, node: &Node) -> Option<Self> {
        let Kind::Container { open, entries, .. } = &node.kind else {
            return None;
        };
        let s = src.as_bytes();
        let spaces = |mut i: usize| {
            while i < s.len() && matches!(s[i], b' ' | b'\t') {
                i += 1;
            }
            i
        };
        let mut chunks = Vec::with_capacity(entries.len());
        let mut from = open + 1;
        for e in entries {
            let body_end = e.value.end;
            let k = spaces(body_end);
            let comma = s.get(k) == Some(&b',');
            let after_start = if comma { k + 1 } else { body_end };
            let c = spaces(after_start);
            let tail = comment_end(s, c).unwrap_or(after_start);
            chunks.push(Chunk {
                prefix: from..e.start,
                comma,
                after: after_start..tail,
            });
            from = tail;
        }
        let first = chunks
            .first()
            .map_or(from..node.end - 1, |c| c.prefix.clone());
        let multiline = src[first.clone()].contains('\n');
        let indent = src[first]
            .rsplit('\n')
            .next()
            .unwrap_or("")
            .chars()
            .filter(|c| c.is_whitespace())
            .collect();
        let line = src[..node.start].rsplit('\n').next().unwrap_or("");
        Some(Layout {
            src,
            head: node.start..open + 1,
            chunks,
            tail: from..node.end - 1,
            close: node.end - 1,
            multiline,
            indent,
            line_indent: line.chars().take_while(|c| c.is_whitespace()).collect(),
            reflow: false,
            col: column(src, open + 1),
        })
    }

    /// Whether the container's entries are on one line.
    pub fn is_inline(&self) -> bool {
        !self.multiline
    }

    /// The same container laid out with its entries on lines of their own, indented one
    /// step (four spaces) from the line it starts on.
    pub fn reflowed(&self) -> Self {
        Layout {
            src: self.src,
            head: self.head.clone(),
            chunks: self
                .chunks
                .iter()
                .map(|c| Chunk {
                    prefix: c.prefix.clone(),
                    comma: c.comma,
                    after: c.after.clone(),
                })
                .collect(),
            tail: self.tail.clone(),
            close: self.close,
            multiline: true,
            indent: format!("{}    ", self.line_indent),
            line_indent: self.line_indent.clone(),
            reflow: true,
            col: self.col,
        }
    }

    /// Whether `text`, put where the container starts, has a line wider than [`WIDTH`].
    pub fn too_wide(&self, text: &str) -> bool {
        let start = column(self.src, self.head.start);
        text.split('\n')
            .enumerate()
            .any(|(k, l)| l.chars().count() + if k == 0 { start } else { 0 } > WIDTH)
    }

    /// The column a new entry starts at.
    pub fn entry_col(&self) -> usize {
        if self.multiline {
            self.indent.chars().count()
        } else {
            self.col
        }
    }

    /// The separator before a moved or new entry at output position `j`.
    fn positional(&self, j: usize) -> String {
        match (self.multiline, j) {
            (true, _) => format!("\n{}", self.indent),
            (false, 0) => self
                .chunks
                .first()
                .map_or(String::new(), |c| self.src[c.prefix.clone()].to_string()),
            (false, _) => " ".to_string(),
        }
    }

    /// The container's text with `outs` as its entries: kept entries keep the comments that
    /// belong to them (the line comments above and a comment after on the same line); the
    /// comma style of the last entry stays; dropped entries take their comments with them.
    pub fn rebuild(&self, outs: &[Out]) -> String {
        let src = self.src;
        let trailing_comma = self.reflow || self.chunks.last().map_or(self.multiline, |c| c.comma);
        let mut s = src[self.head.clone()].to_string();
        // Whether the text so far ends in a line comment (the next part needs a new line).
        let mut in_comment = false;
        let push = |s: &mut String, sep: &str, in_comment: &mut bool| {
            if *in_comment && !sep.starts_with('\n') {
                s.push('\n');
                s.push_str(&self.indent);
            }
            s.push_str(sep);
            *in_comment = false;
        };
        for (j, out) in outs.iter().enumerate() {
            let comma = j + 1 < outs.len() || trailing_comma;
            let (sep, body, after) = match out {
                Out::Keep(i, body) => {
                    let c = &self.chunks[*i];
                    let prefix = &src[c.prefix.clone()];
                    let in_place = match (j, outs.get(j.wrapping_sub(1))) {
                        (0, _) => *i == 0,
                        (_, Some(Out::Keep(p, _))) => p + 1 == *i,
                        _ => false,
                    };
                    let sep = if prefix.contains('\n') || (in_place && !self.reflow) {
                        prefix.to_string()
                    } else {
                        self.positional(j)
                    };
                    (sep, body, &src[c.after.clone()])
                }
                Out::New(body) => (self.positional(j), body, ""),
            };
            push(&mut s, &sep, &mut in_comment);
            s.push_str(body);
            if comma {
                s.push(',');
            }
            s.push_str(after);
            in_comment = after.trim_start().starts_with("//");
        }
        let tail = &src[self.tail.clone()];
        if self.reflow && !tail.contains('\n') {
            push(&mut s, &format!("\n{}", self.line_indent), &mut in_comment);
        } else {
            push(&mut s, tail, &mut in_comment);
        }
        s.push_str(&src[self.close..self.close + 1]);
        s
    }
}
