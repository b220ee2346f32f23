//! Format-preserving writing: a preset saved over the file it came from keeps the file's
//! comments, layout, field order, hex colours and omitted defaults wherever they still apply.
//!
//! The original text, the old preset and the new one are walked together as skeleton trees
//! (`super::ron_tree`); `old` and `new` are compared through their compact serialisations, so
//! a part whose serialisation did not change keeps its original text byte for byte (and is
//! never rewritten by the round-off of the degree ↔ radian conversion).

mod check;
mod render;
mod text;

use super::convert::Preset;
use super::ron_tree::{Entry, Node, parse};
use super::schema::{FrameDef, KeysDef, LayerDef, PresetFile, ShapeDef, WarpDef};
use check::reloads_as;
use render::{Defaults, New};
use text::{Layout, Out, column};

/// Which original item each item of a new list came from (`None`: a new item).
type Pairs = Vec<Option<usize>>;

/// The text of preset `new`, written over `original` (the text `old` was parsed from) so that
/// everything of `original` that still applies is kept:
///
/// * a part whose value did not change keeps its text byte for byte: comments, layout, hex
///   colours, omitted defaults, number formatting;
/// * a changed struct is patched field by field: a changed field gets its new value (patched
///   in turn, or replaced when its shape differs, e.g. a hex colour or a tuple), a field that
///   is now its default is removed with its separator and comments, a new field is inserted
///   after the field that precedes it in the format's order, in the struct's own style (its
///   own line in a multiline struct, inline otherwise);
/// * lists are rebuilt item by item; an item keeps its comments: a comment that ends the line
///   after an item is the item's, other comments belong to the item that follows. Layers are
///   matched by `layer_origin` (for each layer of `new`, the index of the layer of `old` it
///   was, `None` for an added one), keys by `key_origin`, each key's per-layer values by
///   `layer_origin` too. A mapping whose length is not the list's (or that points past the
///   old list) is ignored: then the lists are matched item by item if their lengths agree,
///   and otherwise by the longest common run of unchanged items;
/// * new values are written readably, as the shipped files are: fields at their default
///   left out, on one line if they fit in 100 columns, otherwise wrapped after a comma with
///   the continuation aligned inside the opening delimiter; a one-line list that grows past
///   100 columns is laid out one item per line.
///
/// One default is written even for an unchanged preset: a file without a `name` gets one,
/// since its default, the file's name, would change with a save under another name.
///
/// `old` must be the preset parsed from `original` (or the preset `original` was written
/// for), not the preset as last edited: that is what makes the unchanged parts compare equal.
///
/// The result always loads back as `new` (to the last bit of the degree ↔ radian conversion,
/// as [`PresetFile::to_ron`] does). If the rewritten text does not — an original that the
/// skeleton parser does not follow, or a case the walk gets wrong — the result is
/// `PresetFile::from_preset(new).to_ron()` instead, without the original's comments; a text
/// that does not load back is never returned.
pub fn rewrite(
    original: &str,
    old: &Preset,
    new: &Preset,
    layer_origin: &[Option<usize>],
    key_origin: &[Option<usize>],
) -> String {
    try_rewrite(original, old, new, layer_origin, key_origin)
        .filter(|text| reloads_as(text, new))
        .unwrap_or_else(|| PresetFile::from_preset(new).to_ron())
}

fn try_rewrite(
    original: &str,
    old: &Preset,
    new: &Preset,
    layer_origin: &[Option<usize>],
    key_origin: &[Option<usize>],
) -> Option<String> {
    let given = PresetFile::from_ron(original).ok()?;
    let mut a_file = PresetFile::from_preset(old);
    let mut b_file = PresetFile::from_preset(new);
    let layers = mapping(layer_origin, a_file.layers.len(), b_file.layers.len());
    let key_count = |f: &PresetFile| f.keys.as_ref().map_or(0, |k| k.keys.len());
    let keys = mapping(key_origin, key_count(&a_file), key_count(&b_file));
    implied_defaults(&given, &mut a_file, &mut b_file, layers.as_deref());
    let (a, b) = (compact(&a_file), compact(&b_file));
    let (o_root, a_root, b_root) = (parse(original)?, parse(&a)?, parse(&b)?);
    let walk = Walk {
        o: original,
        a: &a,
        b: &b,
        new: New {
            src: &b,
            defaults: &defaults(),
        },
        layers,
        keys,
    };
    let root = walk.value(&o_root, &a_root, &b_root, &[]);
    Some(format!(
        "{}{root}{}",
        &original[..o_root.start],
        &original[o_root.end..]
    ))
}

/// The file in compact RON with the options presets use (`implicit_some`): equal values give
/// equal texts.
pub(super) fn compact(file: &PresetFile) -> String {
    compact_any(file)
}

fn compact_any<T: serde::Serialize>(value: &T) -> String {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .to_string(value)
        .expect("a preset always serialises")
}

/// The defaults of the format's structs, for writing new values as the shipped files do
/// (`version`, `name` and a key's `direction` have none; `None` options are never written).
fn defaults() -> Defaults {
    fn text<T: serde::Serialize + serde::de::DeserializeOwned>() -> String {
        compact_any(&ron::from_str::<T>("()").expect("all fields have defaults"))
    }
    Defaults::new(&[
        (&["frame"], text::<FrameDef>()),
        (&["layers"], text::<LayerDef>()),
        (&["layers", "shape"], text::<ShapeDef>()),
        (&["layers", "warp"], text::<WarpDef>()),
        (&["keys"], text::<KeysDef>()),
        // A key's direction has no default: only its values per layer do.
        (&["keys", "keys"], "(layers:[])".to_string()),
    ])
}

/// `origin` if it is a mapping from a list of `n_new` items into one of `n_old` (an index
/// used twice counts only the first time), else the identity if the lengths agree.
fn mapping(origin: &[Option<usize>], n_old: usize, n_new: usize) -> Option<Pairs> {
    if origin.len() == n_new && origin.iter().flatten().all(|&i| i < n_old) {
        let mut seen = vec![false; n_old];
        return Some(
            origin
                .iter()
                .map(|o| o.filter(|&i| !std::mem::replace(&mut seen[i], true)))
                .collect(),
        );
    }
    (n_old == n_new).then(|| (0..n_new).map(Some).collect())
}

/// Defaults that depend on more than the field itself, so that an omitted field is kept
/// omitted only where it still means the new value:
///
/// * a missing `name` defaults to the file's name, which a save under another name changes:
///   it is always written once the file changes;
/// * a shape's missing `convex`/`concave` colour is the layer's colour: it stays missing if
///   the new value is the new layer colour, and is written otherwise.
fn implied_defaults(
    given: &PresetFile,
    a: &mut PresetFile,
    b: &mut PresetFile,
    layers: Option<&[Option<usize>]>,
) {
    if given.name.is_none() {
        a.name = None;
    }
    for (j, i) in layers.unwrap_or_default().iter().enumerate() {
        let Some(i) = *i else { continue };
        let color = b.layers[j].color;
        let (Some(gs), Some(sa), Some(sb)) = (
            given.layers.get(i).and_then(|l| l.shape.as_ref()),
            a.layers[i].shape.as_mut(),
            b.layers[j].shape.as_mut(),
        ) else {
            continue;
        };
        for (written, ca, cb) in [
            (gs.convex, &mut sa.convex, &mut sb.convex),
            (gs.concave, &mut sa.concave, &mut sb.concave),
        ] {
            if written.is_some() {
                continue;
            }
            if *cb == Some(color) {
                *cb = *ca;
            } else {
                *ca = None;
            }
        }
    }
}

/// The three trees walked together: the original text `o`, and the compact serialisations of
/// the old (`a`) and new (`b`) presets.
struct Walk<'a> {
    o: &'a str,
    a: &'a str,
    b: &'a str,
    /// How new values are written.
    new: New<'a>,
    layers: Option<Pairs>,
    keys: Option<Pairs>,
}

impl Walk<'_> {
    fn same(&self, a: &Node, b: &Node) -> bool {
        self.a[a.start..a.end] == self.b[b.start..b.end]
    }

    /// The text for original value `o`, which was `a` and is now `b`; `path` is the field
    /// names down to it.
    fn value(&self, o: &Node, a: &Node, b: &Node, path: &[&str]) -> String {
        if self.same(a, b) {
            self.o[o.start..o.end].to_string()
        } else if o.is_struct() && a.is_struct() && b.is_struct() {
            self.patch_struct(o, a, b, path)
        } else if o.is_list() && a.is_list() && b.is_list() {
            self.patch_list(o, a, b, path)
        } else {
            self.new.render(b, path, column(self.o, o.start))
        }
    }

    fn patch_struct(&self, o: &Node, a: &Node, b: &Node, path: &[&str]) -> String {
        let layout = Layout::of(self.o, o).expect("a struct is a container");
        let name = |e: &Entry| e.name.clone().unwrap_or_default();
        let fields = o.entries();
        // Fields the original leaves out (its default, or a new field) that changed, each after
        // the original field that precedes it in `b`.
        let mut added: Vec<(Option<usize>, String)> = Vec::new();
        let mut anchor = None;
        for e in b.entries() {
            let n = name(e);
            if let Some(i) = fields.iter().position(|f| name(f) == n) {
                anchor = Some(i);
            } else if a.field(&n).is_none_or(|av| !self.same(av, &e.value)) {
                let col = layout.entry_col() + n.chars().count() + 2;
                let sub: Vec<&str> = path.iter().copied().chain([n.as_str()]).collect();
                let v = self.new.render(&e.value, &sub, col);
                added.push((anchor, format!("{n}: {v}")));
            }
        }
        let added_at = |at: Option<usize>| {
            added
                .iter()
                .filter(move |(x, _)| *x == at)
                .map(|(_, t)| Out::New(t.clone()))
        };
        let mut outs: Vec<Out> = added_at(None).collect();
        for (i, f) in fields.iter().enumerate() {
            let n = name(f);
            let head = &self.o[f.start..f.value.start];
            let sub: Vec<&str> = path.iter().copied().chain([n.as_str()]).collect();
            match (a.field(&n), b.field(&n)) {
                (Some(av), Some(bv)) => {
                    let v = self.value(&f.value, av, bv, &sub);
                    outs.push(Out::Keep(i, format!("{head}{v}")));
                }
                (None, Some(bv)) => {
                    let v = self.new.render(bv, &sub, column(self.o, f.value.start));
                    outs.push(Out::Keep(i, format!("{head}{v}")));
                }
                // Now the default: removed.
                (Some(_), None) => {}
                // A default written out, still the default.
                (None, None) => outs.push(Out::Keep(i, self.o[f.start..f.value.end].into())),
            }
            outs.extend(added_at(Some(i)));
        }
        layout.rebuild(&outs)
    }

    fn patch_list(&self, o: &Node, a: &Node, b: &Node, path: &[&str]) -> String {
        let layout = Layout::of(self.o, o).expect("a list is a container");
        let (oe, ae, be) = (o.entries(), a.entries(), b.entries());
        let pairs = self.pairs(path, oe.len(), ae, be);
        let kept: Vec<Option<String>> = pairs
            .iter()
            .zip(be)
            .map(|(p, bj)| p.map(|i| self.value(&oe[i].value, &ae[i].value, &bj.value, path)))
            .collect();
        let outs = |layout: &Layout| -> Vec<Out> {
            kept.iter()
                .zip(&pairs)
                .zip(be)
                .map(|((k, p), bj)| match (k, p) {
                    (Some(text), Some(i)) => Out::Keep(*i, text.clone()),
                    _ => Out::New(self.new.render(&bj.value, path, layout.entry_col())),
                })
                .collect()
        };
        let text = layout.rebuild(&outs(&layout));
        // An inline list that grows too wide goes on lines of its own.
        if layout.is_inline() && pairs.contains(&None) && layout.too_wide(&text) {
            let reflowed = layout.reflowed();
            return reflowed.rebuild(&outs(&reflowed));
        }
        text
    }

    /// Which original item each new item of the list at `path` is.
    fn pairs(&self, path: &[&str], n_o: usize, ae: &[Entry], be: &[Entry]) -> Pairs {
        if n_o != ae.len() {
            return vec![None; be.len()];
        }
        let map = match path {
            ["layers"] => self.layers.clone(),
            ["keys", "keys"] => self.keys.clone(),
            ["keys", "keys", "layers"] => self.layers.as_ref().map(|m| {
                (0..be.len())
                    .map(|l| m.get(l).copied().flatten().filter(|&i| i < n_o))
                    .collect()
            }),
            _ => None,
        };
        map.unwrap_or_else(|| {
            if n_o == be.len() {
                (0..n_o).map(Some).collect()
            } else {
                self.lcs(ae, be)
            }
        })
    }

    /// The longest common subsequence of unchanged items.
    fn lcs(&self, ae: &[Entry], be: &[Entry]) -> Pairs {
        let (n, m) = (ae.len(), be.len());
        let eq = |i: usize, j: usize| self.same(&ae[i].value, &be[j].value);
        let mut t = vec![vec![0usize; m + 1]; n + 1];
        for i in (0..n).rev() {
            for j in (0..m).rev() {
                t[i][j] = if eq(i, j) {
                    t[i + 1][j + 1] + 1
                } else {
                    t[i + 1][j].max(t[i][j + 1])
                };
            }
        }
        let mut pairs = vec![None; m];
        let (mut i, mut j) = (0, 0);
        while i < n && j < m {
            if eq(i, j) {
                pairs[j] = Some(i);
                (i, j) = (i + 1, j + 1);
            } else if t[i + 1][j] >= t[i][j + 1] {
                i += 1;
            } else {
                j += 1;
            }
        }
        pairs
    }
}
