//! Finds where a field path (`layers[2].cut_off`) sits in a RON text, so validation errors found
//! after parsing still point at a line and column. A small skeleton parser: it knows structs and
//! tuples `( … )`, lists `[ … ]`, maps `{ … }`, `name: value` fields, strings, chars, comments
//! and scalars, and nothing about types.

/// A 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column (characters), from 1.
    pub col: usize,
}

#[derive(Debug)]
enum Node {
    /// A struct, tuple or map: named fields (with the field name's offset) and positional items.
    Group {
        fields: Vec<(String, usize, Spanned)>,
        items: Vec<Spanned>,
    },
    List(Vec<Spanned>),
    Scalar,
}

/// A node and the byte range of its value.
#[derive(Debug)]
struct Spanned {
    start: usize,
    end: usize,
    node: Node,
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn skip(&mut self) {
        loop {
            while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
                self.i += 1;
            }
            if self.s[self.i..].starts_with(b"//") {
                while self.i < self.s.len() && self.s[self.i] != b'\n' {
                    self.i += 1;
                }
            } else if self.s[self.i..].starts_with(b"/*") {
                let mut depth = 0;
                while self.i < self.s.len() {
                    if self.s[self.i..].starts_with(b"/*") {
                        depth += 1;
                        self.i += 2;
                    } else if self.s[self.i..].starts_with(b"*/") {
                        depth -= 1;
                        self.i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        self.i += 1;
                    }
                }
            } else {
                return;
            }
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.s.get(self.i).copied()
    }

    /// A value starting at the cursor. Tolerant of a truncated text: an open group or list
    /// ends at the end of the text.
    fn value(&mut self, depth: usize) -> Option<Spanned> {
        self.skip();
        let start = self.i;
        if depth > 64 {
            return None;
        }
        // An optional struct name before `(`: `Some(…)`, `Layer(…)`.
        let mut j = self.i;
        while j < self.s.len() && (self.s[j].is_ascii_alphanumeric() || self.s[j] == b'_') {
            j += 1;
        }
        let after_ident = {
            let mut k = j;
            while k < self.s.len() && self.s[k].is_ascii_whitespace() {
                k += 1;
            }
            k
        };
        if j > self.i && self.s.get(after_ident) == Some(&b'(') {
            self.i = after_ident;
        }
        match self.s.get(self.i)? {
            b'(' | b'{' => {
                let close = if self.s[self.i] == b'(' { b')' } else { b'}' };
                self.i += 1;
                let (mut fields, mut items) = (Vec::new(), Vec::new());
                while let Some(c) = self.peek() {
                    match c {
                        c if c == close => {
                            self.i += 1;
                            break;
                        }
                        b',' => self.i += 1,
                        _ => {
                            // `name: value`, or a positional value.
                            let save = self.i;
                            let mut k = self.i;
                            while k < self.s.len()
                                && (self.s[k].is_ascii_alphanumeric() || self.s[k] == b'_')
                            {
                                k += 1;
                            }
                            let name = String::from_utf8_lossy(&self.s[save..k]).into_owned();
                            self.i = k;
                            if k > save && self.peek() == Some(b':') {
                                self.i += 1;
                                match self.value(depth + 1) {
                                    Some(v) => fields.push((name, save, v)),
                                    None => {
                                        let end = self.i;
                                        fields.push((name, save, leaf(end, end)));
                                        break;
                                    }
                                }
                            } else {
                                self.i = save;
                                match self.value(depth + 1) {
                                    Some(v) => items.push(v),
                                    None => break,
                                }
                            }
                        }
                    }
                }
                Some(Spanned {
                    start,
                    end: self.i,
                    node: Node::Group { fields, items },
                })
            }
            b'[' => {
                self.i += 1;
                let mut items = Vec::new();
                loop {
                    match self.peek() {
                        None => break,
                        Some(b']') => {
                            self.i += 1;
                            break;
                        }
                        Some(b',') => self.i += 1,
                        Some(_) => match self.value(depth + 1) {
                            Some(v) => items.push(v),
                            None => break,
                        },
                    }
                }
                Some(Spanned {
                    start,
                    end: self.i,
                    node: Node::List(items),
                })
            }
            b'"' | b'\'' => {
                let quote = self.s[self.i];
                self.i += 1;
                while self.i < self.s.len() && self.s[self.i] != quote {
                    if self.s[self.i] == b'\\' {
                        self.i += 1;
                    }
                    self.i += 1;
                }
                self.i = (self.i + 1).min(self.s.len());
                Some(leaf(start, self.i))
            }
            _ => {
                while self.i < self.s.len()
                    && !matches!(self.s[self.i], b',' | b')' | b']' | b'}' | b':')
                    && !self.s[self.i].is_ascii_whitespace()
                {
                    self.i += 1;
                }
                (self.i > start).then_some(leaf(start, self.i))
            }
        }
    }
}

fn leaf(start: usize, end: usize) -> Spanned {
    Spanned {
        start,
        end,
        node: Node::Scalar,
    }
}

fn parse(text: &str) -> Option<Spanned> {
    Parser {
        s: text.as_bytes(),
        i: 0,
    }
    .value(0)
}

/// The position of the field name (or list item) at `path` in `text`, or of the deepest part
/// of the path that exists (the first value of the text for a path that is not there at all;
/// the end of the text if it holds no value).
pub fn locate(text: &str, path: &str) -> Position {
    let Some(root) = parse(text) else {
        return position(text, text.len());
    };
    let mut node = &root;
    let mut at = root.start;
    for segment in split_path(path) {
        let next = match (segment, &node.node) {
            (Segment::Field(name), Node::Group { fields, .. }) => fields
                .iter()
                .find(|(n, _, _)| *n == name)
                .map(|(_, offset, v)| (*offset, v)),
            (Segment::Index(i), Node::List(items) | Node::Group { items, .. }) => {
                items.get(i).map(|v| (v.start, v))
            }
            _ => None,
        };
        match next {
            Some((offset, v)) => {
                at = offset;
                node = v;
            }
            None => break,
        }
    }
    position(text, at)
}

/// The field path (`layers[2].cut_off`) of the innermost value at byte `offset` of `text`
/// (empty at the top level).
pub fn path_at(text: &str, offset: usize) -> String {
    let Some(root) = parse(text) else {
        return String::new();
    };
    let len = text.len();
    // Ranges are half-open, except that a value cut off by the end of the text holds it.
    let within = |start: usize, end: usize| offset >= start && (offset < end || end >= len);
    let mut path = String::new();
    let mut node = &root;
    loop {
        let (fields, items): (&[(String, usize, Spanned)], &[Spanned]) = match &node.node {
            Node::Group { fields, items } => (fields, items),
            Node::List(items) => (&[], items),
            Node::Scalar => return path,
        };
        if let Some((name, _, v)) = fields
            .iter()
            .find(|(_, key, v)| within(*key, v.end.max(*key + 1)))
        {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(name);
            node = v;
        } else if let Some((i, v)) = items
            .iter()
            .enumerate()
            .find(|(_, v)| within(v.start, v.end))
        {
            path.push_str(&format!("[{i}]"));
            node = v;
        } else {
            return path;
        }
    }
}

/// Byte offset of a 1-based line and column (characters).
pub fn offset_of(text: &str, line: usize, col: usize) -> usize {
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            return offset
                + l.char_indices()
                    .nth(col.saturating_sub(1))
                    .map_or(l.len(), |(b, _)| b);
        }
        offset += l.len();
    }
    text.len()
}

enum Segment<'a> {
    Field(&'a str),
    Index(usize),
}

fn split_path(path: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, rest) = part.split_once('[').unwrap_or((part, ""));
        if !name.is_empty() {
            out.push(Segment::Field(name));
        }
        for idx in rest.split('[') {
            if let Ok(i) = idx.trim_end_matches(']').parse() {
                out.push(Segment::Index(i));
            }
        }
    }
    out
}

/// Line and column (1-based, in characters) of byte `offset`.
pub fn position(text: &str, offset: usize) -> Position {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Position { line, col }
}
