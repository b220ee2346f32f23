//! Finds where a field path (`layers[2].cut_off`) sits in a RON text, so validation errors found
//! after parsing still point at a line and column, and which field a syntax error's position is
//! in. It reads the text's skeleton with the module's one RON parser, in its tolerant mode
//! ([`super::ron_tree::parse_tolerant`]), so a broken or truncated text is read as far as it
//! goes.

use super::ron_tree::{Kind, Node, parse_tolerant};

/// A 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column (characters), from 1.
    pub col: usize,
}

/// The named entries of a container (name, name's offset, value) and its positional ones.
fn split(node: &Node) -> (Vec<(&str, usize, &Node)>, Vec<&Node>) {
    let mut fields = Vec::new();
    let mut items = Vec::new();
    for e in node.entries() {
        match &e.name {
            Some(name) => fields.push((name.as_str(), e.start, &e.value)),
            None => items.push(&e.value),
        }
    }
    (fields, items)
}

/// The position of the field name (or list item) at `path` in `text`, or of the deepest part
/// of the path that exists (the first value of the text for a path that is not there at all;
/// the end of the text if it holds no value).
pub fn locate(text: &str, path: &str) -> Position {
    let Some(root) = parse_tolerant(text) else {
        return position(text, text.len());
    };
    let mut node = &root;
    let mut at = root.start;
    for segment in split_path(path) {
        let (fields, items) = split(node);
        let next = match segment {
            Segment::Field(name) => fields
                .into_iter()
                .find(|(n, _, _)| *n == name)
                .map(|(_, offset, v)| (offset, v)),
            Segment::Index(i) => items.get(i).map(|v| (v.start, *v)),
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
    let Some(root) = parse_tolerant(text) else {
        return String::new();
    };
    let len = text.len();
    // Ranges are half-open, except that a value cut off by the end of the text holds it.
    let within = |start: usize, end: usize| offset >= start && (offset < end || end >= len);
    let mut path = String::new();
    let mut node = &root;
    loop {
        if matches!(node.kind, Kind::Scalar) {
            return path;
        }
        let (fields, items) = split(node);
        if let Some((name, _, v)) = fields
            .into_iter()
            .find(|(_, key, v)| within(*key, v.end.max(*key + 1)))
        {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(name);
            node = v;
        } else if let Some((i, v)) = items
            .into_iter()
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
