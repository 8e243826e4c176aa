//! Inside-intervals along a ray and the CSG set operations on them
//! (Roth 1982). Each end carries the outward surface normal there.

use glam::DVec3;

/// One end of an inside interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct End {
    /// Ray parameter.
    pub t: f64,
    /// Outward normal (unnormalised, in the ray's space); zero when not
    /// computed (an interval clipped by the ray's range).
    pub normal: DVec3,
}

/// A t-interval where the ray is inside the solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// Where the ray enters.
    pub enter: End,
    /// Where the ray leaves.
    pub exit: End,
}

/// Sorted, disjoint inside-intervals.
pub type Spans = Vec<Span>;

/// Intervals shorter than this (relative to |t|) are rounding noise.
const TINY: f64 = 1e-10;

fn tiny(s: &Span) -> bool {
    let len = s.exit.t - s.enter.t;
    len.is_finite() && len <= TINY * (1.0 + s.enter.t.abs().max(s.exit.t.abs()))
}

/// Drops numerically tiny intervals and joins touching ones.
pub fn clean(v: &mut Spans) {
    v.retain(|s| !tiny(s));
    // Merged in place: the first `kept` spans are the result so far.
    let mut kept: usize = 0;
    for i in 0..v.len() {
        let s = v[i];
        match kept.checked_sub(1).map(|k| &mut v[k]) {
            Some(l) if s.enter.t <= l.exit.t => {
                if s.exit.t > l.exit.t {
                    l.exit = s.exit;
                }
            }
            _ => {
                v[kept] = s;
                kept += 1;
            }
        }
    }
    v.truncate(kept);
}

/// A ∪ B.
pub fn union(a: &[Span], b: &[Span]) -> Spans {
    let mut all: Spans = a.iter().chain(b).copied().collect();
    all.sort_by(|x, y| x.enter.t.total_cmp(&y.enter.t));
    clean(&mut all);
    all
}

/// A ∩ B.
pub fn intersection(a: &[Span], b: &[Span]) -> Spans {
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let enter = if a[i].enter.t >= b[j].enter.t {
            a[i].enter
        } else {
            b[j].enter
        };
        let exit = if a[i].exit.t <= b[j].exit.t {
            a[i].exit
        } else {
            b[j].exit
        };
        if enter.t < exit.t {
            out.push(Span { enter, exit });
        }
        if a[i].exit.t < b[j].exit.t {
            i += 1;
        } else {
            j += 1;
        }
    }
    clean(&mut out);
    out
}

/// A \ B: inside A and outside B. Leaving B means entering the result,
/// so B's normals flip.
pub fn difference(a: &[Span], b: &[Span]) -> Spans {
    let flip = |e: End| End {
        t: e.t,
        normal: -e.normal,
    };
    let mut comp = Vec::with_capacity(b.len() + 1);
    let mut start = End {
        t: f64::NEG_INFINITY,
        normal: DVec3::ZERO,
    };
    for s in b {
        comp.push(Span {
            enter: start,
            exit: flip(s.enter),
        });
        start = flip(s.exit);
    }
    comp.push(Span {
        enter: start,
        exit: End {
            t: f64::INFINITY,
            normal: DVec3::ZERO,
        },
    });
    intersection(a, &comp)
}

/// Keeps the parts inside `[t0, t1]`.
pub fn clip(v: &mut Spans, t0: f64, t1: f64) {
    v.retain(|s| s.exit.t > t0 && s.enter.t < t1);
    for s in v.iter_mut() {
        if s.enter.t < t0 {
            s.enter = End {
                t: t0,
                normal: DVec3::ZERO,
            };
        }
        if s.exit.t > t1 {
            s.exit = End {
                t: t1,
                normal: DVec3::ZERO,
            };
        }
    }
    clean(v);
}

/// How thick, relative to 1 + |t|, a sheet is: ten times what [`clean`]
/// drops as rounding noise, far below any feature a ray resolves.
const SHEET: f64 = 1e-9;

/// The open surface of `surface` inside `clip` (POV-Ray's `clipped_by`):
/// each crossing of `surface`'s boundary strictly inside `(t0, t1)` that
/// lies inside some span of `clip` becomes a sheet, a span of thickness
/// `SHEET` (1e-9 of 1 + |t|) whose entry normal faces the ray (an exit's outward normal
/// turned round: the ray sees the inside of the cut surface). A sheet
/// takes part in the set operations above as a very thin solid.
pub fn sheets(surface: &[Span], clip: &[Span], t0: f64, t1: f64) -> Spans {
    let mut out = Spans::new();
    let mut k = 0;
    let events = surface
        .iter()
        .flat_map(|s| [(s.enter.t, s.enter.normal), (s.exit.t, -s.exit.normal)]);
    for (t, n) in events {
        // The ends of the ray's range are no crossings.
        if !(t > t0 && t < t1) {
            continue;
        }
        while k < clip.len() && clip[k].exit.t <= t {
            k += 1;
        }
        if k < clip.len() && clip[k].enter.t < t {
            out.push(Span {
                enter: End { t, normal: n },
                exit: End {
                    t: t + SHEET * (1.0 + t.abs()),
                    normal: -n,
                },
            });
        }
    }
    clean(&mut out);
    out
}

#[cfg(test)]
pub(crate) fn span(a: f64, b: f64) -> Span {
    Span {
        enter: End {
            t: a,
            normal: DVec3::X,
        },
        exit: End {
            t: b,
            normal: DVec3::Y,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn inside(v: &[Span], t: f64) -> bool {
        v.iter().any(|s| s.enter.t < t && t < s.exit.t)
    }

    fn spans_strategy() -> impl Strategy<Value = Spans> {
        prop::collection::vec(0.0f64..100.0, 0..12).prop_map(|mut ts| {
            ts.sort_by(f64::total_cmp);
            ts.dedup();
            ts.chunks_exact(2).map(|c| span(c[0], c[1])).collect()
        })
    }

    proptest! {
        /// A sheet stands at every end of `a` inside `b`, and nowhere else.
        #[test]
        fn sheets_are_the_ends_inside_the_clip(a in spans_strategy(), b in spans_strategy()) {
            let s = sheets(&a, &b, -1.0, 101.0);
            let ends: Vec<f64> = a.iter().flat_map(|x| [x.enter.t, x.exit.t]).collect();
            let want: Vec<f64> = ends.iter().copied().filter(|&t| inside(&b, t)).collect();
            let got: Vec<f64> = s.iter().map(|x| x.enter.t).collect();
            prop_assert_eq!(got, want);
            for x in &s {
                prop_assert!(x.exit.t > x.enter.t && x.exit.t - x.enter.t < 1e-6);
            }
        }

        /// Set operations agree with point membership sampling.
        #[test]
        fn csg_matches_membership(a in spans_strategy(), b in spans_strategy(), probes in prop::collection::vec(0.0f64..100.0, 200)) {
            let u = union(&a, &b);
            let i = intersection(&a, &b);
            let d = difference(&a, &b);
            for t in probes {
                // Skip probes on an end (membership there is a matter of convention).
                let on_end = a.iter().chain(&b).any(|s| (s.enter.t - t).abs() < 1e-7 || (s.exit.t - t).abs() < 1e-7);
                if on_end { continue; }
                let (ia, ib) = (inside(&a, t), inside(&b, t));
                prop_assert_eq!(inside(&u, t), ia || ib);
                prop_assert_eq!(inside(&i, t), ia && ib);
                prop_assert_eq!(inside(&d, t), ia && !ib);
            }
            for v in [&u, &i, &d] {
                for w in v.windows(2) {
                    prop_assert!(w[0].exit.t < w[1].enter.t);
                }
            }
        }
    }

    #[test]
    fn difference_flips_normals_of_the_cut() {
        let d = difference(&[span(0.0, 10.0)], &[span(2.0, 4.0)]);
        assert_eq!(d.len(), 2);
        assert_eq!(d[0].exit.t, 2.0);
        assert_eq!(d[0].exit.normal, -DVec3::X);
        assert_eq!(d[1].enter.normal, -DVec3::Y);
    }

    #[test]
    fn tiny_intervals_are_dropped() {
        let mut v = vec![span(1.0, 1.0 + 1e-13), span(2.0, 3.0)];
        clean(&mut v);
        assert_eq!(v.len(), 1);
    }
}
