//! Pruned views: a field restricted to a box, keeping only the primitives
//! whose support meets it. Inside the box the view's values equal the full
//! field's (the dropped terms are exact zeros or exact constants).

use crate::compile::{combine, Builder, Item, Nary, Op, Tape};
use crate::{Aabb, Field};

enum Pruned {
    Const(f64),
    Node(u32),
}

impl Field {
    /// The field restricted to `region`: equal to `self` at every point of
    /// the box, usually with far fewer primitives.
    pub fn prune(&self, region: &Aabb) -> Field {
        let mut b = Builder::new(self.tape.iso);
        let mut scratch = Vec::new();
        let root = match prune_node(&self.tape, self.root, region, &mut b, &mut scratch) {
            Pruned::Const(c) => b.constant(c),
            Pruned::Node(id) => id,
        };
        b.tape.finish(root);
        Field::whole(b.tape)
    }
}

fn prune_node(t: &Tape, id: u32, region: &Aabb, b: &mut Builder, scratch: &mut Vec<u32>) -> Pruned {
    let node = &t.nodes[id as usize];
    if !node.support.intersects(region) {
        return Pruned::Const(node.outside);
    }
    match &node.op {
        Op::Const(c) => Pruned::Const(*c),
        Op::Shape(s) => Pruned::Node(b.shape(t.shapes[*s as usize].restricted(region))),
        Op::Transform {
            fwd, inv, child, ..
        } => match prune_node(t, *child, &region.transform(inv), b, scratch) {
            Pruned::Const(c) => Pruned::Const(c),
            Pruned::Node(c) => Pruned::Node(b.transform(*fwd, *inv, c)),
        },
        Op::Warp { warp, child } => {
            match prune_node(t, *child, &warp.inverse_box(region), b, scratch) {
                Pruned::Const(c) => Pruned::Const(c),
                Pruned::Node(c) => Pruned::Node(b.warp(*warp, c)),
            }
        }
        Op::Nary {
            kind,
            start,
            end,
            bvh,
        } => {
            let items = &t.items[*start as usize..*end as usize];
            // Candidate offsets in item order. Items the BVH skipped have an
            // exact zero there.
            let mut cand = std::mem::take(scratch);
            cand.clear();
            match bvh {
                Some(h) => {
                    let h = &t.bvhs[*h as usize];
                    h.query(region, &mut cand);
                    cand.extend_from_slice(&h.always);
                    cand.sort_unstable();
                }
                None => cand.extend(0..items.len() as u32),
            }
            let head_missed = cand.first() != Some(&0);
            let rest_missed = items.len() - cand.len() > usize::from(head_missed);
            let mut entries: Vec<(u32, Entry)> = Vec::with_capacity(cand.len() + 2);
            if head_missed {
                entries.push((0, Entry::Const(0.0)));
            }
            for &off in cand.iter() {
                let e = match items[off as usize] {
                    Item::Prim(i) => {
                        let s = t.prim_support[i as usize];
                        if s.intersects(region) && reaches(&t.prims[i as usize], region) {
                            Entry::Item(b.prim(t.prims[i as usize].clone(), Some(s)))
                        } else {
                            Entry::Const(0.0)
                        }
                    }
                    Item::Node(i) => match prune_node(t, i, region, b, &mut Vec::new()) {
                        Pruned::Const(c) => Entry::Const(c),
                        Pruned::Node(n) => Entry::Item(Item::Node(n)),
                    },
                };
                entries.push((off, e));
            }
            if rest_missed {
                entries.push((u32::MAX, Entry::Const(0.0)));
            }
            *scratch = cand;
            finish(*kind, entries, t.iso, b)
        }
    }
}

/// False when the primitive is exactly zero on the whole region: its
/// distance bound keeps q = d²/R² above the support with a margin that
/// rounding cannot cross (the AABB test alone keeps a box's corners).
fn reaches(p: &crate::Primitive, region: &Aabb) -> bool {
    match p.potential.support() {
        None => true,
        Some(r) => {
            let lo = p.skeleton.distance_squared_bound(region).lo * p.inv_radius_squared();
            lo < r * r * (1.0 + 1e-9)
        }
    }
}

#[derive(Clone, Copy)]
enum Entry {
    Item(Item),
    Const(f64),
}

/// Rebuilds an n-ary node from the kept items and the constants that stand
/// for the pruned ones, so that its value inside the region is unchanged to
/// the last bit.
fn finish(kind: Nary, entries: Vec<(u32, Entry)>, iso: f64, b: &mut Builder) -> Pruned {
    let consts = |es: &[(u32, Entry)]| -> Vec<f64> {
        es.iter()
            .filter_map(|e| match e.1 {
                Entry::Const(c) => Some(c),
                Entry::Item(_) => None,
            })
            .collect()
    };
    let items_of = |es: &[(u32, Entry)]| -> Vec<Item> {
        es.iter()
            .filter_map(|e| match e.1 {
                Entry::Item(it) => Some(it),
                Entry::Const(_) => None,
            })
            .collect()
    };
    let out = match kind {
        // Zeros add nothing to a sum (nor a smooth union's sum of powers);
        // other constants keep their place so the order of additions holds.
        Nary::Blend | Nary::SmoothUnion(_) => {
            let mut items = Vec::with_capacity(entries.len());
            for (_, e) in &entries {
                match *e {
                    Entry::Item(it) => items.push(it),
                    Entry::Const(c) if (kind == Nary::Blend && c != 0.0) || c > 0.0 => {
                        items.push(Item::Node(b.constant(c)))
                    }
                    Entry::Const(_) => {}
                }
            }
            if items.is_empty() {
                return Pruned::Const(combine(kind, std::iter::empty(), iso));
            }
            items
        }
        // Max and min are exactly associative and commutative: all the
        // constants fold into one.
        Nary::Union | Nary::Intersection | Nary::Clip => {
            let cs = consts(&entries);
            let mut items = items_of(&entries);
            if items.is_empty() {
                return Pruned::Const(combine(kind, cs.into_iter(), iso));
            }
            if !cs.is_empty() {
                let c = combine(kind, cs.into_iter(), iso);
                items.insert(0, Item::Node(b.constant(c)));
            }
            items
        }
        // The first child keeps its place. The removed parts' constants
        // fold into one: min over (2 iso - c) is 2 iso - max c, exactly.
        Nary::Difference => {
            let (head, rest) = entries
                .split_first()
                .expect("a difference has a first child");
            let cs = consts(rest);
            let rest_items = items_of(rest);
            if let (Entry::Const(h), true) = (head.1, rest_items.is_empty()) {
                return Pruned::Const(combine(kind, std::iter::once(h).chain(cs), iso));
            }
            let mut items = vec![match head.1 {
                Entry::Item(it) => it,
                Entry::Const(c) => Item::Node(b.constant(c)),
            }];
            if !cs.is_empty() {
                let m = cs.into_iter().fold(f64::NEG_INFINITY, f64::max);
                items.push(Item::Node(b.constant(m)));
            }
            items.extend(rest_items);
            items
        }
    };
    // A lone node in a sum, max or min is that node.
    if let (Nary::Blend | Nary::Union | Nary::Intersection | Nary::Clip, [Item::Node(n)]) =
        (kind, out.as_slice())
    {
        return Pruned::Node(*n);
    }
    Pruned::Node(b.nary(kind, out))
}
