//! The skeleton of a RON text with byte spans: groups `( … )`/`{ … }` with named fields and
//! positional items, lists `[ … ]`, and scalars (numbers, identifiers, strings, chars), with
//! comments and `#![…]` attributes skipped; entries in text order, with where each container's
//! delimiter is. Nothing about types. The one parser of the preset module: [`parse`] refuses a
//! malformed text (the rewrite of [`super::edit`] works only on what it understands);
//! [`parse_tolerant`] reads as much of a broken or truncated text as it can (where errors
//! point, [`super::locate`]).

/// A value and the byte range of its text (an identifier before a group, `Some(…)`, included).
#[derive(Debug)]
pub(crate) struct Node {
    pub start: usize,
    pub end: usize,
    pub kind: Kind,
}

#[derive(Debug)]
pub(crate) enum Kind {
    /// A group (`list: false`) or list (`list: true`); `open` is the offset of its opening
    /// delimiter, `end - 1` that of its closing one.
    Container {
        open: usize,
        list: bool,
        entries: Vec<Entry>,
    },
    Scalar,
}

/// An entry of a container: a named field (`name: value`) or a positional value.
#[derive(Debug)]
pub(crate) struct Entry {
    pub name: Option<String>,
    /// The offset of the name, or of the value for a positional entry.
    pub start: usize,
    pub value: Node,
}

impl Node {
    /// The entries of a container (none for a scalar).
    pub fn entries(&self) -> &[Entry] {
        match &self.kind {
            Kind::Container { entries, .. } => entries,
            Kind::Scalar => &[],
        }
    }

    /// Whether this is a group whose entries are all named: a struct.
    pub fn is_struct(&self) -> bool {
        matches!(&self.kind, Kind::Container { list: false, entries, .. }
            if entries.iter().all(|e| e.name.is_some()))
    }

    /// Whether this is a list.
    pub fn is_list(&self) -> bool {
        matches!(self.kind, Kind::Container { list: true, .. })
    }

    /// The field called `name`, if this is a group that has one.
    pub fn field(&self, name: &str) -> Option<&Node> {
        self.entries()
            .iter()
            .find(|e| e.name.as_deref() == Some(name))
            .map(|e| &e.value)
    }
}

/// Parses a whole text: one value, with only whitespace and comments around it; `None` for a
/// malformed text.
pub(crate) fn parse(text: &str) -> Option<Node> {
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
        tolerant: false,
    };
    let root = p.value(0)?;
    p.skip();
    (p.i == p.s.len()).then_some(root)
}

/// Parses as much of `text` as it can: an open group or list ends at the end of the text, a
/// stray character ends the container it is in, an unterminated string runs to the end. `None`
/// only for a text without a value.
pub(crate) fn parse_tolerant(text: &str) -> Option<Node> {
    Parser {
        s: text.as_bytes(),
        i: 0,
        tolerant: true,
    }
    .value(0)
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    /// Read a broken text as far as possible instead of refusing it.
    tolerant: bool,
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

impl Parser<'_> {
    fn at(&self, pat: &[u8]) -> bool {
        self.s[self.i..].starts_with(pat)
    }

    /// Skips whitespace, comments (nested block comments too) and inner attributes.
    fn skip(&mut self) {
        loop {
            while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
                self.i += 1;
            }
            if self.at(b"//") {
                while self.i < self.s.len() && self.s[self.i] != b'\n' {
                    self.i += 1;
                }
            } else if self.at(b"/*") || self.at(b"#![") {
                let (open, close) = if self.at(b"/*") {
                    (&b"/*"[..], &b"*/"[..])
                } else {
                    (&b"["[..], &b"]"[..])
                };
                let mut depth = 0;
                while self.i < self.s.len() {
                    if self.at(open) {
                        depth += 1;
                        self.i += open.len();
                    } else if self.at(close) {
                        depth -= 1;
                        self.i += close.len();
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

    fn value(&mut self, depth: usize) -> Option<Node> {
        self.skip();
        let start = self.i;
        if depth > 64 || self.i >= self.s.len() {
            return None;
        }
        // An identifier directly before `(`: a struct or variant name, `Some`.
        let mut j = self.i;
        while j < self.s.len() && is_ident(self.s[j]) {
            j += 1;
        }
        let mut k = j;
        while k < self.s.len() && self.s[k].is_ascii_whitespace() {
            k += 1;
        }
        if j > self.i && self.s.get(k) == Some(&b'(') {
            self.i = k;
        }
        match self.s[self.i] {
            c @ (b'(' | b'{' | b'[') => self.container(start, c, depth),
            b'"' | b'\'' => self.quoted(start),
            b'r' if matches!(self.s.get(self.i + 1), Some(b'"' | b'#')) => self.raw(start),
            _ => {
                while self.i < self.s.len()
                    && !matches!(self.s[self.i], b',' | b')' | b']' | b'}' | b':' | b'/')
                    && !self.s[self.i].is_ascii_whitespace()
                {
                    self.i += 1;
                }
                (self.i > start).then_some(leaf(start, self.i))
            }
        }
    }

    fn container(&mut self, start: usize, open: u8, depth: usize) -> Option<Node> {
        let close = match open {
            b'(' => b')',
            b'{' => b'}',
            _ => b']',
        };
        let at = self.i;
        self.i += 1;
        let mut entries = Vec::new();
        let closed = loop {
            self.skip();
            match self.s.get(self.i).copied() {
                None if self.tolerant => break false,
                None => return None,
                Some(c) if c == close => break true,
                Some(b')' | b']' | b'}') if self.tolerant => break false,
                Some(b')' | b']' | b'}') => return None,
                Some(_) => {}
            }
            let entry_start = self.i;
            let mut k = self.i;
            while k < self.s.len() && is_ident(self.s[k]) {
                k += 1;
            }
            self.i = k;
            self.skip();
            let name = if open != b'[' && k > entry_start && self.at(b":") {
                self.i += 1;
                Some(String::from_utf8_lossy(&self.s[entry_start..k]).into_owned())
            } else {
                self.i = entry_start;
                None
            };
            let Some(value) = self.value(depth + 1) else {
                if !self.tolerant {
                    return None;
                }
                // A name without a value (the text ends, or a stray character follows).
                if name.is_some() {
                    entries.push(Entry {
                        name,
                        start: entry_start,
                        value: leaf(self.i, self.i),
                    });
                }
                break false;
            };
            entries.push(Entry {
                name,
                start: entry_start,
                value,
            });
            self.skip();
            match self.s.get(self.i).copied() {
                Some(b',') => self.i += 1,
                Some(c) if c == close => {}
                _ if self.tolerant => {}
                _ => return None,
            }
        };
        if closed {
            self.i += 1;
        }
        Some(Node {
            start,
            end: self.i,
            kind: Kind::Container {
                open: at,
                list: open == b'[',
                entries,
            },
        })
    }

    fn quoted(&mut self, start: usize) -> Option<Node> {
        let quote = self.s[self.i];
        self.i += 1;
        while self.i < self.s.len() && self.s[self.i] != quote {
            self.i += if self.s[self.i] == b'\\' { 2 } else { 1 };
        }
        if self.i >= self.s.len() {
            self.i = self.s.len();
            return self.tolerant.then(|| leaf(start, self.i));
        }
        self.i += 1;
        Some(leaf(start, self.i))
    }

    /// A raw string, `r"…"` or `r#"…"#` (any number of `#`).
    fn raw(&mut self, start: usize) -> Option<Node> {
        self.i += 1;
        let hashes = self.s[self.i..].iter().take_while(|&&c| c == b'#').count();
        self.i += hashes;
        if self.s.get(self.i) != Some(&b'"') {
            return None;
        }
        self.i += 1;
        let mut end = vec![b'"'];
        end.extend(std::iter::repeat_n(b'#', hashes));
        while self.i < self.s.len() && !self.at(&end) {
            self.i += 1;
        }
        (self.i < self.s.len()).then(|| {
            self.i += end.len();
            leaf(start, self.i)
        })
    }
}

fn leaf(start: usize, end: usize) -> Node {
    Node {
        start,
        end,
        kind: Kind::Scalar,
    }
}
