//! New values written readably: the format's defaults left out, long values wrapped.

use super::text::WIDTH;
use crate::preset::ron_tree::{Entry, Kind, Node};

/// The format's defaults, by the field path of the struct they are for (a list item's path
/// is its list's): new values leave out the fields that are their default.
pub(super) struct Defaults {
    text: String,
    at: Vec<(&'static [&'static str], Node)>,
}

impl Defaults {
    /// Defaults from `(path, compact serialisation of the default struct)` pairs.
    pub fn new(defaults: &[(&'static [&'static str], String)]) -> Self {
        let mut text = String::new();
        let mut at = Vec::new();
        for (path, t) in defaults {
            let offset = text.len();
            text.push_str(t);
            if let Some(node) = crate::preset::ron_tree::parse(&text[offset..]) {
                at.push((*path, shifted(node, offset)));
            }
        }
        Defaults { text, at }
    }

    /// The entries of `node` (in `src`, at `path`) that a new value writes: all but the
    /// fields equal to their default.
    fn shown<'n>(&self, src: &str, node: &'n Node, path: &[&str]) -> Vec<&'n Entry> {
        let default = self.at.iter().find(|(p, _)| *p == path).map(|(_, n)| n);
        node.entries()
            .iter()
            .filter(|e| {
                let d = default.zip(e.name.as_deref()).and_then(|(d, n)| d.field(n));
                d.is_none_or(|d| self.text[d.start..d.end] != src[e.value.start..e.value.end])
            })
            .collect()
    }
}

/// `node` with its offsets moved by `by`.
fn shifted(node: Node, by: usize) -> Node {
    let kind = match node.kind {
        Kind::Scalar => Kind::Scalar,
        Kind::Container {
            open,
            list,
            entries,
        } => Kind::Container {
            open: open + by,
            list,
            entries: entries
                .into_iter()
                .map(|e| Entry {
                    name: e.name,
                    start: e.start + by,
                    value: shifted(e.value, by),
                })
                .collect(),
        },
    };
    Node {
        start: node.start + by,
        end: node.end + by,
        kind,
    }
}

/// A new value to write: `node` of `src` (a compact serialisation), at field path `path`,
/// with the format's `defaults` left out.
pub(super) struct New<'a> {
    pub src: &'a str,
    pub defaults: &'a Defaults,
}

impl New<'_> {
    fn child<'p>(path: &[&'p str], e: &'p Entry) -> Vec<&'p str> {
        let mut p = path.to_vec();
        p.extend(e.name.as_deref());
        p
    }

    fn entry_text(&self, path: &[&str], e: &Entry, col: Option<usize>) -> String {
        let name = e.name.as_ref().map_or(String::new(), |n| format!("{n}: "));
        let sub = Self::child(path, e);
        let value = match col {
            None => self.flat(&e.value, &sub),
            Some(c) => self.render(&e.value, &sub, c + name.chars().count()),
        };
        format!("{name}{value}")
    }

    /// `node` on one line, with a space after each comma and colon.
    fn flat(&self, node: &Node, path: &[&str]) -> String {
        let Kind::Container { open, .. } = &node.kind else {
            return self.src[node.start..node.end].to_string();
        };
        let inner: Vec<String> = (self.defaults.shown(self.src, node, path).into_iter())
            .map(|e| self.entry_text(path, e, None))
            .collect();
        let (head, close) = (
            &self.src[node.start..open + 1],
            &self.src[node.end - 1..node.end],
        );
        format!("{head}{}{close}", inner.join(", "))
    }

    /// `node` as text starting at column `col`: on one line if it fits in [`WIDTH`] columns
    /// or holds only scalars (a colour, a vector), otherwise its entries filled onto lines
    /// aligned after the opening delimiter (as the shipped presets wrap long layers).
    pub fn render(&self, node: &Node, path: &[&str], col: usize) -> String {
        let one = self.flat(node, path);
        let Kind::Container { open, entries, .. } = &node.kind else {
            return one;
        };
        let atoms = entries.iter().all(|e| matches!(e.value.kind, Kind::Scalar));
        if atoms || col + one.chars().count() <= WIDTH {
            return one;
        }
        let inner = col + 1;
        let mut s = self.src[node.start..open + 1].to_string();
        let mut at = inner;
        for (k, e) in self
            .defaults
            .shown(self.src, node, path)
            .into_iter()
            .enumerate()
        {
            let width = self.entry_text(path, e, None).chars().count();
            if k > 0 {
                s.push(',');
                if at + 2 + width <= WIDTH {
                    s.push(' ');
                    at += 2;
                } else {
                    s.push('\n');
                    s.extend(std::iter::repeat_n(' ', inner));
                    at = inner;
                }
            }
            let text = self.entry_text(path, e, Some(at));
            at = match text.rfind('\n') {
                Some(n) => text[n + 1..].chars().count(),
                None => at + text.chars().count(),
            };
            s.push_str(&text);
        }
        s.push_str(&self.src[node.end - 1..node.end]);
        s
    }
}
