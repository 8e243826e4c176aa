//! Analytic shapes: sphere, box, capped cylinder and cone, torus, plane and
//! super-ellipsoid. Each is a signed distance `sd` (negative inside) and
//! enters the BlobTree as the field `iso − clamp(sd, −w, w)`: its surface
//! is `sd = 0` whatever the iso, it combines with blobs by max / min, and
//! the clamp at `w` (the shape's own size) gives it a finite support, so
//! pruning and ray clipping work as they do for blobs.

use crate::algebraic::{poly_bound, poly_gradient, poly_value};
use crate::distance::{
    axial, box2, box_distance, box_gradient, clipped, clipped_gradient, cone_distance, disc_box,
    lipschitz_bound,
};
use crate::fractal::{julia, julia_radius, mandelbulb, BULB_RADIUS};
use crate::function::FunctionTape;
use crate::superquadric::{
    ratio_ellipsoid, super_gauge, super_hyperboloid, super_hyperboloid_bound, super_toroid,
    super_toroid_bound, widened,
};
use crate::{
    Aabb, CustomLeaf, Function, Interval, JuliaFractal, Leaf, Quadric, Term, TriangleMesh,
};
use glam::{DVec2, DVec3};

/// An analytic solid.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Shape {
    /// A ball.
    Sphere {
        /// Centre.
        center: DVec3,
        /// Radius (> 0).
        radius: f64,
    },
    /// An axis-aligned box.
    Box {
        /// Lowest corner.
        min: DVec3,
        /// Highest corner (> `min` on every axis).
        max: DVec3,
    },
    /// A cylinder closed by flat caps at `base` and `cap`.
    Cylinder {
        /// Centre of one cap.
        base: DVec3,
        /// Centre of the other cap.
        cap: DVec3,
        /// Radius (> 0).
        radius: f64,
    },
    /// A cone frustum closed by flat caps (one radius may be 0).
    Cone {
        /// Centre of one cap.
        base: DVec3,
        /// Radius there (≥ 0).
        base_radius: f64,
        /// Centre of the other cap.
        cap: DVec3,
        /// Radius there (≥ 0).
        cap_radius: f64,
    },
    /// A torus about the +y axis through the origin.
    Torus {
        /// Distance from the axis to the tube's centre line (≥ 0).
        major: f64,
        /// Radius of the tube (> 0).
        minor: f64,
    },
    /// The half-space `normal · x ≤ offset` (POV-Ray's plane).
    Plane {
        /// Outward normal (non-zero; need not be unit length).
        normal: DVec3,
        /// Offset along the normal, in units of its length.
        offset: f64,
    },
    /// POV-Ray's superellipsoid in the unit cube:
    /// `(|x|^(2/e) + |y|^(2/e))^(e/n) + |z|^(2/n) ≤ 1`.
    Superellipsoid {
        /// East-west exponent (> 0).
        e: f64,
        /// North-south exponent (> 0).
        n: f64,
    },
    /// Barr's super-toroid about +y: a tube of radius `minor` around the
    /// circle of radius `major`, squared off by the exponents (e around the
    /// axis, n across the tube; 1 and 1 make the torus).
    SuperToroid {
        /// Radius of the centre circle (≥ 0).
        major: f64,
        /// Radius of the tube (> 0).
        minor: f64,
        /// Exponent around the axis (> 0).
        e: f64,
        /// Exponent across the tube (> 0).
        n: f64,
    },
    /// Barr's super-hyperboloid about +y, of one sheet
    /// `ρ^(2/n) − |y|^(2/n) ≤ 1` or two `|y|^(2/n) − ρ^(2/n) ≥ 1`, with
    /// `ρ = (|x|^(2/e) + |z|^(2/e))^(e/2)`; optionally cut to a box.
    SuperHyperboloid {
        /// Exponent around the axis (> 0).
        e: f64,
        /// Exponent along the axis (> 0).
        n: f64,
        /// Two sheets instead of one.
        #[cfg_attr(feature = "serde", serde(default))]
        two_sheets: bool,
        /// Keep only the part inside this box.
        #[cfg_attr(feature = "serde", serde(default))]
        clip: Option<Aabb>,
    },
    /// Blanc & Schlick's ratio-ellipsoid in the unit cube: the
    /// super-ellipsoid with each power replaced by the rational
    /// `g_p(t) = t / (p + (1 − p) t)`: `g_n(g_e(x²) + g_e(y²)) + g_n(z²) ≤ 1`.
    /// p < 1 is pinched, p > 1 boxy, 1 and 1 the unit sphere.
    RatioEllipsoid {
        /// Parameter in x and y (> 0).
        e: f64,
        /// Parameter along z (> 0).
        n: f64,
    },
    /// White & Nylander's Mandelbulb (about +y), traced by its distance
    /// estimate; inside where the orbit stays bounded for `iterations`.
    Mandelbulb {
        /// The power (8 is the classic bulb), in [2, 16].
        power: f64,
        /// Iteration depth, 1 to [`crate::MAX_FRACTAL_ITERATIONS`].
        iterations: u32,
    },
    /// The quaternion Julia set of `q² + c`, sliced at w = 0.
    Julia {
        /// The constant c as (1, i, j, k) components.
        c: [f64; 4],
        /// Iteration depth, 1 to [`crate::MAX_FRACTAL_ITERATIONS`].
        iterations: u32,
    },
    /// A quadric `P(x) ≤ 0`, optionally cut to a box (then closed by it).
    Quadric {
        /// The quadric.
        quadric: Quadric,
        /// Keep only the part inside this box.
        #[cfg_attr(feature = "serde", serde(default))]
        clip: Option<Aabb>,
    },
    /// A user's function `f(x, y, z) ≤ 0` (see [`Function`]).
    Function(Function),
    /// A triangle mesh: a closed one as a solid, an open one as a shell
    /// (see [`TriangleMesh`]).
    Mesh(TriangleMesh),
    /// POV-Ray's `julia_fractal`: the points whose orbit passes its first
    /// n escape tests (see [`JuliaFractal`]).
    JuliaFractal(JuliaFractal),
    /// A library user's own leaf (see [`crate::Leaf`]); code, not data, so
    /// scene files cannot hold it.
    #[cfg_attr(feature = "serde", serde(skip))]
    Custom(CustomLeaf),
    /// A polynomial surface `Σ c·xⁱyʲzᵏ ≤ 0` of degree ≤ 8, optionally cut
    /// to a box (then closed by it).
    Polynomial {
        /// The terms.
        terms: Vec<Term>,
        /// Keep only the part inside this box.
        #[cfg_attr(feature = "serde", serde(default))]
        clip: Option<Aabb>,
    },
}

/// All shape kinds, for reports and coverage tests.
pub const SHAPE_KINDS: [&str; 18] = [
    "sphere",
    "box",
    "cylinder",
    "cone",
    "torus",
    "plane",
    "superellipsoid",
    "supertoroid",
    "superhyperboloid",
    "ratioellipsoid",
    "mandelbulb",
    "julia",
    "quadric",
    "polynomial",
    "function",
    "mesh",
    "julia_fractal",
    "custom",
];

/// Registers the shapes that are [`Leaf`]s: built-ins written against the
/// users' trait, and the users' own. Everything else asks them through it
/// (kind, bounds, value, gradient, interval and slope bounds, parameter
/// checks, and the tracer's robust walk), so that such a leaf costs its own
/// file, its variant in [`Shape`], and its name in this one line.
macro_rules! register_leaves {
    ($($variant:ident),+ $(,)?) => {
        impl Shape {
            /// This shape as a [`Leaf`], when it is one.
            pub fn leaf(&self) -> Option<&dyn Leaf> {
                match self {
                    $(Shape::$variant(l) => Some(AsLeaf::as_leaf(l)),)+
                    _ => None,
                }
            }
        }

        /// The or-pattern of the registered leaves' variants, for the
        /// matches that hand them to [`Shape::leaf`].
        macro_rules! leaf_variants {
            () => { $(Shape::$variant(_))|+ };
        }
        pub(crate) use leaf_variants;
    };
}

register_leaves!(JuliaFractal, Custom);

/// A registered leaf's variant payload seen as the trait object.
trait AsLeaf {
    fn as_leaf(&self) -> &dyn Leaf;
}

impl<T: Leaf> AsLeaf for T {
    fn as_leaf(&self) -> &dyn Leaf {
        self
    }
}

impl AsLeaf for CustomLeaf {
    fn as_leaf(&self) -> &dyn Leaf {
        &*self.0
    }
}

impl Shape {
    /// A short name of the kind.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Cone { .. } => "cone",
            Shape::Torus { .. } => "torus",
            Shape::Plane { .. } => "plane",
            Shape::Superellipsoid { .. } => "superellipsoid",
            Shape::SuperToroid { .. } => "supertoroid",
            Shape::SuperHyperboloid { .. } => "superhyperboloid",
            Shape::RatioEllipsoid { .. } => "ratioellipsoid",
            Shape::Mandelbulb { .. } => "mandelbulb",
            Shape::Julia { .. } => "julia",
            Shape::Quadric { .. } => "quadric",
            Shape::Polynomial { .. } => "polynomial",
            Shape::Function(_) => "function",
            Shape::Mesh(_) => "mesh",
            leaf_variants!() => self.leaf().expect("a leaf").kind(),
        }
    }

    /// The tightest axis-aligned box around the solid (infinite for a plane).
    pub fn bounds(&self) -> Aabb {
        match *self {
            Shape::Sphere { center, radius } => Aabb::cube(center, radius),
            Shape::Box { min, max } => Aabb::new(min, max),
            Shape::Cylinder { base, cap, radius } => disc_box(base, cap, radius, radius),
            Shape::Cone {
                base,
                base_radius,
                cap,
                cap_radius,
            } => disc_box(base, cap, base_radius, cap_radius),
            Shape::Torus { major, minor } => {
                let r = major + minor;
                Aabb::new(DVec3::new(-r, -minor, -r), DVec3::new(r, minor, r))
            }
            Shape::Plane { .. } => Aabb::INFINITE,
            Shape::Superellipsoid { .. } | Shape::RatioEllipsoid { .. } => {
                Aabb::cube(DVec3::ZERO, 1.0)
            }
            Shape::Mandelbulb { .. } => Aabb::cube(DVec3::ZERO, BULB_RADIUS),
            Shape::Julia { c, .. } => Aabb::cube(DVec3::ZERO, julia_radius(c)),
            Shape::SuperToroid { major, minor, .. } => {
                let r = major + minor;
                Aabb::new(DVec3::new(-r, -minor, -r), DVec3::new(r, minor, r))
            }
            Shape::Quadric { clip, .. }
            | Shape::Polynomial { clip, .. }
            | Shape::SuperHyperboloid { clip, .. } => clip.unwrap_or(Aabb::INFINITE),
            Shape::Function(ref f) => f.clip().unwrap_or(Aabb::INFINITE),
            Shape::Mesh(ref m) => m.bounds(),
            leaf_variants!() => self.leaf().expect("a leaf").bounds(),
        }
    }

    /// The clamp width `w`: half the box's diagonal (infinite for a plane).
    pub fn clamp_width(&self) -> f64 {
        let b = self.bounds();
        if b.is_finite() {
            b.half_diagonal().max(1e-300)
        } else {
            f64::INFINITY
        }
    }

    /// Signed distance, negative inside. Exact for every kind but the
    /// super-ellipsoid, whose `ρ(x) − 1` (ρ its gauge, homogeneous of
    /// degree 1) is at least the distance to the unit cube outside it.
    pub fn distance(&self, x: DVec3) -> f64 {
        match *self {
            Shape::Sphere { center, radius } => (x - center).length() - radius,
            Shape::Box { min, max } => box_distance(min, max, x),
            Shape::Cylinder { base, cap, radius } => {
                let (rho, h, len) = axial(x, base, cap);
                box2(DVec2::new(rho - radius, (h - 0.5 * len).abs() - 0.5 * len))
            }
            Shape::Cone {
                base,
                base_radius,
                cap,
                cap_radius,
            } => cone_distance(x, base, base_radius, cap, cap_radius),
            Shape::Torus { major, minor } => {
                let q = DVec2::new(DVec2::new(x.x, x.z).length() - major, x.y);
                q.length() - minor
            }
            Shape::Plane { normal, offset } => {
                let l = normal.length();
                (normal.dot(x) - offset * l) / l
            }
            Shape::Superellipsoid { e, n } => super_gauge(x.abs(), e, n) - 1.0,
            Shape::SuperToroid { major, minor, e, n } => super_toroid(x, major, minor, e, n),
            Shape::SuperHyperboloid {
                e,
                n,
                two_sheets,
                clip,
            } => clipped(super_hyperboloid(x, e, n, two_sheets), clip, x),
            Shape::RatioEllipsoid { e, n } => ratio_ellipsoid(x.abs(), e, n),
            // Distance estimates, floored by the distance to a ball that
            // holds the set (so the value grows past the support).
            Shape::Mandelbulb { power, iterations } => {
                mandelbulb(x, power, iterations).max(x.length() - BULB_RADIUS)
            }
            Shape::Julia { c, iterations } => {
                julia(x, c, iterations).max(x.length() - julia_radius(c))
            }
            // Algebraic values, not distances; a clip box cuts by max.
            Shape::Quadric { quadric, clip } => clipped(quadric.value(x), clip, x),
            Shape::Polynomial { ref terms, clip } => clipped(poly_value(terms, x), clip, x),
            Shape::Function(ref f) => clipped(tape(f).value(x), f.clip(), x),
            Shape::Mesh(ref m) => m.distance(x),
            // Leaves whose values are not distances are cut by their own
            // box outside it, so that there they are at least its distance
            // away, as every leaf's support promises (the sign is theirs:
            // their surface lies inside the box).
            leaf_variants!() => {
                let l = self.leaf().expect("a leaf");
                clipped(l.value(x), own_box_about(l.bounds(), &Aabb::new(x, x)), x)
            }
        }
    }

    /// How far `x` is from the surface the tracer draws: `|distance|`,
    /// but for a mesh's shell the triangles themselves (POV-Ray's
    /// surfaces are drawn there, not at the shell's faces).
    pub fn surface_distance(&self, x: DVec3) -> f64 {
        match self {
            // |±d| for a solid, the triangles for a shell: no inside test.
            Shape::Mesh(m) => m.unsigned_distance(x),
            _ => self.distance(x).abs(),
        }
    }

    /// Gradient of [`Shape::distance`]: analytic where it is simple,
    /// central differences for the cone and the super-ellipsoid.
    pub fn distance_gradient(&self, x: DVec3) -> DVec3 {
        match *self {
            Shape::Sphere { center, .. } => (x - center).normalize_or_zero(),
            Shape::Box { min, max } => box_gradient(min, max, x),
            Shape::Quadric { quadric, clip } => {
                clipped_gradient(quadric.value(x), quadric.gradient(x), clip, x)
            }
            Shape::Polynomial { ref terms, clip } => {
                clipped_gradient(poly_value(terms, x), poly_gradient(terms, x), clip, x)
            }
            Shape::Function(ref f) => {
                let (v, g) = tape(f).value_and_gradient(x);
                clipped_gradient(v, g, f.clip(), x)
            }
            Shape::Mesh(ref m) => m.gradient(x),
            leaf_variants!() => {
                let l = self.leaf().expect("a leaf");
                let (v, g) = l.value_and_gradient(x);
                clipped_gradient(v, g, own_box_about(l.bounds(), &Aabb::new(x, x)), x)
            }
            Shape::Torus { major, .. } => {
                let r = DVec2::new(x.x, x.z).length();
                if r == 0.0 {
                    return DVec3::new(0.0, x.y.signum(), 0.0);
                }
                let q = DVec2::new(r - major, x.y);
                let l = q.length().max(1e-300);
                DVec3::new(q.x * x.x / r, q.y, q.x * x.z / r) / l
            }
            Shape::Plane { normal, .. } => normal.normalize(),
            Shape::Cylinder { .. }
            | Shape::Cone { .. }
            | Shape::Superellipsoid { .. }
            | Shape::SuperToroid { .. }
            | Shape::SuperHyperboloid { .. }
            | Shape::RatioEllipsoid { .. }
            | Shape::Mandelbulb { .. }
            | Shape::Julia { .. } => {
                let h = 1e-7 * (1.0 + x.abs().max_element());
                let d =
                    |e: DVec3| (self.distance(x + e * h) - self.distance(x - e * h)) / (2.0 * h);
                DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z))
            }
        }
    }

    /// A conservative interval of [`Shape::distance`] over a box.
    pub fn distance_bound(&self, b: &Aabb) -> Interval {
        // The superquadrics grow with |x|, |y|, |z| (or |ρ − R|): their
        // extremes over the box are at its nearest and farthest points from
        // each axis.
        let lo = DVec3::ZERO.max(b.min).max(-b.max);
        let hi = b.min.abs().max(b.max.abs());
        let clip_bound = |v: Interval, clip: Option<Aabb>| match clip {
            None => v,
            Some(c) => v.max(lipschitz_bound(|p| box_distance(c.min, c.max, p), b)),
        };
        match *self {
            // Distance estimates promise a sign, not a slope: a box is
            // surely outside when the estimate at its centre exceeds its
            // half-diagonal; the values themselves are only bounded by the
            // clamp.
            Shape::Mandelbulb { .. } | Shape::Julia { .. } => {
                let lo = if self.distance(b.center()) > b.half_diagonal() {
                    0.0
                } else {
                    crate::fractal::INSIDE
                };
                return Interval::new(lo, f64::INFINITY);
            }
            Shape::Superellipsoid { e, n } => {
                return widened(super_gauge(lo, e, n) - 1.0, super_gauge(hi, e, n) - 1.0)
            }
            Shape::RatioEllipsoid { e, n } => {
                return widened(ratio_ellipsoid(lo, e, n), ratio_ellipsoid(hi, e, n))
            }
            Shape::SuperToroid { major, minor, e, n } => {
                return super_toroid_bound(lo, hi, major, minor, e, n)
            }
            Shape::SuperHyperboloid {
                e,
                n,
                two_sheets,
                clip,
            } => return clip_bound(super_hyperboloid_bound(lo, hi, e, n, two_sheets), clip),
            _ => {}
        }
        if let Shape::Quadric { quadric, clip } = self {
            return clip_bound(quadric.bound(b), *clip);
        }
        if let Shape::Polynomial { terms, clip } = self {
            return clip_bound(poly_bound(terms, b), *clip);
        }
        if let Shape::Function(f) = self {
            return clip_bound(tape(f).bound(b), f.clip());
        }
        if let Some(l) = self.leaf() {
            return cut_bound(l.bound(b), l.bounds(), b).0;
        }
        if let Shape::Plane { normal, offset } = *self {
            let n = normal / normal.length();
            let c = b.center();
            let h = (b.size() * 0.5).dot(n.abs());
            let d = n.dot(c) - offset;
            let slack = 1e-12 * (1.0 + c.abs().max_element() + offset.abs() + h);
            return Interval::new(d - h - slack, d + h + slack);
        }
        // The others are exact distances, 1-Lipschitz.
        lipschitz_bound(|p| self.distance(p), b)
    }
}

/// A leaf's own bounding box as its clip, when it is finite: see
/// [`Shape::distance`].
pub(crate) fn own_box(b: Aabb) -> Option<Aabb> {
    b.is_finite().then_some(b)
}

/// [`own_box`] for a query about `region` (a point or a box): `None` when
/// the region lies inside the leaf's box, where the cut changes nothing
/// (the leaf is positive on its box's faces, so inside it the plain value
/// and the cut one agree in sign, and the plain one is kept: its bounds are
/// the tighter).
pub(crate) fn own_box_about(b: Aabb, region: &Aabb) -> Option<Aabb> {
    own_box(b).filter(|b| !(b.contains(region.min) && b.contains(region.max)))
}

/// The bound over `b` of a leaf cut by its own box `own` (see
/// [`Shape::distance`]) from the bound `v` of its plain value, and whether
/// the cut may be the value somewhere in `b`: the plain bound inside the
/// box, the max with the box's distance wholly outside it, and between
/// the two where `b` straddles a face.
pub(crate) fn cut_bound(v: Interval, own: Aabb, b: &Aabb) -> (Interval, bool) {
    if own_box_about(own, b).is_none() {
        return (v, false);
    }
    let d = lipschitz_bound(|p| box_distance(own.min, own.max, p), b);
    let apart = b.max.cmplt(own.min).any() || b.min.cmpgt(own.max).any();
    let cut = if apart {
        v.max(d)
    } else {
        Interval::new(v.lo, v.hi.max(d.hi))
    };
    (cut, d.hi >= v.lo)
}

/// A validated function's tape (validation compiles it; an unvalidated
/// one that does not compile reads as a constant, empty function).
pub(crate) fn tape(f: &Function) -> &FunctionTape {
    static EMPTY: std::sync::OnceLock<std::sync::Arc<FunctionTape>> = std::sync::OnceLock::new();
    match f.compile() {
        Ok(t) => t,
        Err(_) => EMPTY.get_or_init(|| {
            Function::new("1")
                .compile()
                .expect("a constant compiles")
                .clone()
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ShapeLeaf;

    fn all() -> Vec<Shape> {
        vec![
            Shape::Sphere {
                center: DVec3::new(0.1, 0.2, -0.3),
                radius: 1.2,
            },
            Shape::Box {
                min: DVec3::new(-1.0, -0.5, -0.25),
                max: DVec3::new(1.0, 0.5, 0.75),
            },
            Shape::Cylinder {
                base: DVec3::new(0.0, -1.0, 0.2),
                cap: DVec3::new(0.3, 1.0, 0.0),
                radius: 0.6,
            },
            Shape::Cone {
                base: DVec3::new(0.0, -1.0, 0.0),
                base_radius: 1.0,
                cap: DVec3::new(0.2, 1.0, 0.1),
                cap_radius: 0.3,
            },
            Shape::Torus {
                major: 1.0,
                minor: 0.3,
            },
            Shape::Plane {
                normal: DVec3::new(0.0, 2.0, 1.0),
                offset: 0.5,
            },
            Shape::Superellipsoid { e: 0.5, n: 2.5 },
            Shape::SuperToroid {
                major: 1.0,
                minor: 0.3,
                e: 0.5,
                n: 2.0,
            },
            Shape::SuperHyperboloid {
                e: 0.6,
                n: 1.5,
                two_sheets: false,
                clip: Some(Aabb::cube(DVec3::ZERO, 1.2)),
            },
            Shape::RatioEllipsoid { e: 0.3, n: 2.0 },
            Shape::Mandelbulb {
                power: 8.0,
                iterations: 6,
            },
            Shape::Julia {
                c: [-0.2, 0.6, 0.2, 0.0],
                iterations: 8,
            },
            Shape::Quadric {
                quadric: Quadric::HyperboloidOne { a: 0.5, c: 0.8 },
                clip: Some(Aabb::cube(DVec3::ZERO, 1.5)),
            },
            Shape::Polynomial {
                terms: vec![
                    Term::new(1.0, 4, 0, 0),
                    Term::new(1.0, 0, 2, 2),
                    Term::new(-1.0, 0, 0, 0),
                ],
                clip: None,
            },
            Shape::Function({
                Function::new("max(abs(x) - a, hypot(y, z) - 0.5) + 0.1 * sin(4 * x)")
                    .with_param("a", 1.2)
                    .with_clip(Some(Aabb::cube(DVec3::ZERO, 1.0)))
            }),
            Shape::Mesh(crate::leaf::tests::sphere(10)),
            Shape::JuliaFractal(JuliaFractal::new([-0.083, 0.0, -0.83, -0.025], 8)),
            Shape::Custom(CustomLeaf::new(crate::custom::tests::Capsule {
                a: DVec3::new(-0.8, 0.1, 0.0),
                b: DVec3::new(0.7, -0.3, 0.4),
                r: 0.45,
            })),
        ]
    }

    fn points() -> Vec<DVec3> {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
        };
        (0..2000)
            .map(|_| DVec3::new(next(), next(), next()))
            .collect()
    }

    #[test]
    fn every_kind_is_listed() {
        let kinds: Vec<_> = all().iter().map(|s| s.kind()).collect();
        assert_eq!(kinds, SHAPE_KINDS);
    }

    #[test]
    fn distances_are_exact_where_known() {
        let s = Shape::Sphere {
            center: DVec3::ZERO,
            radius: 1.0,
        };
        assert_eq!(s.distance(DVec3::new(3.0, 0.0, 0.0)), 2.0);
        let b = Shape::Box {
            min: DVec3::splat(-1.0),
            max: DVec3::splat(1.0),
        };
        assert!((b.distance(DVec3::new(2.0, 2.0, 0.0)) - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(b.distance(DVec3::new(0.5, 0.0, 0.0)), -0.5);
        let t = Shape::Torus {
            major: 2.0,
            minor: 0.5,
        };
        assert_eq!(t.distance(DVec3::new(0.0, 0.0, 2.0)), -0.5);
        assert_eq!(t.distance(DVec3::ZERO), 2f64.hypot(0.0) - 0.5);
        let c = Shape::Cylinder {
            base: DVec3::ZERO,
            cap: DVec3::new(0.0, 2.0, 0.0),
            radius: 1.0,
        };
        assert!((c.distance(DVec3::new(3.0, 1.0, 0.0)) - 2.0).abs() < 1e-15);
        assert!((c.distance(DVec3::new(0.0, 3.0, 0.0)) - 1.0).abs() < 1e-15);
        assert!((c.distance(DVec3::new(0.0, 1.0, 0.0)) + 1.0).abs() < 1e-15);
        // A cone of half-angle 45° with apex at the cap: distance from a
        // point on the axis below the apex is h·sin(45°).
        let k = Shape::Cone {
            base: DVec3::ZERO,
            base_radius: 1.0,
            cap: DVec3::new(0.0, 1.0, 0.0),
            cap_radius: 0.0,
        };
        let d = k.distance(DVec3::new(0.0, 0.8, 0.0));
        assert!(
            (d + 0.2 * std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12,
            "{d}"
        );
        let d = k.distance(DVec3::new(1.0, 1.0, 0.0));
        assert!((d - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12, "{d}");
        let se = Shape::Superellipsoid { e: 1.0, n: 1.0 };
        // e = n = 1 is the unit sphere.
        assert!((se.distance(DVec3::new(0.0, 0.0, 2.0)) - 1.0).abs() < 1e-15);
        assert!((se.distance(DVec3::new(0.6, 0.8, 0.0))).abs() < 1e-15);
    }

    #[test]
    fn superellipsoid_gauge_dominates_the_cube_distance() {
        let s = Shape::Superellipsoid { e: 0.3, n: 0.2 };
        for p in points() {
            let q = p.abs().max_element() - 1.0;
            assert!(s.distance(p) >= q - 1e-12, "{p}");
        }
    }

    #[test]
    fn gradients_match_central_differences() {
        for s in all() {
            for p in points() {
                let d = s.distance(p);
                if d.abs() < 1e-3 {
                    continue;
                }
                let g = s.distance_gradient(p);
                let h = 1e-6;
                let f = |e: DVec3| (s.distance(p + e * h) - s.distance(p - e * h)) / (2.0 * h);
                let c = DVec3::new(f(DVec3::X), f(DVec3::Y), f(DVec3::Z));
                let c2 = {
                    let h = 1e-4;
                    let f = |e: DVec3| (s.distance(p + e * h) - s.distance(p - e * h)) / (2.0 * h);
                    DVec3::new(f(DVec3::X), f(DVec3::Y), f(DVec3::Z))
                };
                // Skip kinks (edges of boxes and caps): two step sizes disagree.
                if (c - c2).length() > 1e-4 * (1.0 + c.length()) {
                    continue;
                }
                assert!(
                    (g - c).length() <= 1e-5 * (1.0 + c.length()),
                    "{} at {p}: {g} vs {c}",
                    s.kind()
                );
            }
        }
    }

    #[test]
    fn bounds_hold_and_supports_are_outside_constant() {
        let pts = points();
        for s in all() {
            let leaf = ShapeLeaf {
                shape: s.clone(),
                material: None,
            };
            let sup = leaf.support();
            for w in pts.chunks(8) {
                let b = Aabb::from_points(w[..2].iter().copied());
                let iv = leaf.bound(&b, 0.5);
                for k in 0..27 {
                    let t = DVec3::new((k % 3) as f64, (k / 3 % 3) as f64, (k / 9) as f64) * 0.5;
                    let x = b.min + (b.max - b.min) * t;
                    let v = leaf.value(x, 0.5);
                    assert!(iv.contains(v), "{}: {v} not in {iv:?}", s.kind());
                }
                for &x in w {
                    if !sup.contains(x) {
                        assert_eq!(leaf.value(x, 0.5), leaf.outside(0.5), "{}", s.kind());
                    }
                }
            }
        }
    }
}
