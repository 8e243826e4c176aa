//! Semantic checks of a tree, run before any work. Each error names the
//! path to the offending value, e.g. `tree.children[3].radius`.

use crate::{BlobTree, Node, Primitive, Shape, Skeleton, MAX_DEPTH};
use glam::DVec3;

/// A semantic error in a model, located by its path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ModelError {
    /// Path to the bad value, e.g. `tree.children[3].radius`.
    pub path: String,
    /// What is wrong and what was expected.
    pub message: String,
    /// Where the value at `path` is text (a function's expression): the
    /// byte offset of the mistake inside it.
    pub at: Option<usize>,
}

fn err(path: &str, field: &str, message: impl Into<String>) -> ModelError {
    ModelError {
        path: if field.is_empty() {
            path.to_string()
        } else {
            format!("{path}.{field}")
        },
        message: message.into(),
        at: None,
    }
}

/// The largest magnitude a model's number may have: squares and products
/// of two such numbers stay finite, so distances, q = d²/R² and bounds
/// never overflow into infinities and NaNs (a plane 1e300 away made the
/// tracer bisect NaN bounds without end).
pub const MAX_MAGNITUDE: f64 = 1e100;

/// The smallest radius: 1/R² stays finite.
pub const MIN_RADIUS: f64 = 1e-100;

fn finite(path: &str, field: &str, v: f64) -> Result<(), ModelError> {
    if !v.is_finite() {
        return Err(err(
            path,
            field,
            format!("expected a finite number, got {v}"),
        ));
    }
    if v.abs() > MAX_MAGNITUDE {
        return Err(err(
            path,
            field,
            format!("expected a number within ±{MAX_MAGNITUDE:e}, got {v}"),
        ));
    }
    Ok(())
}

fn finite3(path: &str, field: &str, v: DVec3) -> Result<(), ModelError> {
    // The path is only built for an error: a million primitives pay no
    // formatting.
    if v.is_finite() && v.abs().max_element() <= MAX_MAGNITUDE {
        return Ok(());
    }
    ModelError::finite3(&err(path, field, "").path, v)
}

impl ModelError {
    /// Refuses a vector with a NaN or infinite coordinate, at `path`.
    pub fn finite3(path: &str, v: DVec3) -> Result<(), ModelError> {
        if !v.is_finite() {
            return Err(err(
                path,
                "",
                format!("expected finite coordinates, got {v}"),
            ));
        }
        if v.abs().max_element() > MAX_MAGNITUDE {
            return Err(err(
                path,
                "",
                format!("expected coordinates within ±{MAX_MAGNITUDE:e}, got {v}"),
            ));
        }
        Ok(())
    }
}

fn positive(path: &str, field: &str, v: f64) -> Result<(), ModelError> {
    finite(path, field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(err(path, field, format!("expected a value > 0, got {v}")))
    }
}

impl BlobTree {
    /// Checks the whole tree; paths start at `base` (the scene uses `tree`).
    pub fn validate_at(&self, base: &str) -> Result<(), ModelError> {
        if !self.iso.is_finite() {
            return Err(ModelError {
                path: "iso".into(),
                message: format!("expected a finite number, got {}", self.iso),
                at: None,
            });
        }
        validate_node(&self.root, base, 1)
    }

    /// Calls `f` with the path of every primitive (shared subtrees once per use).
    pub fn for_each_primitive(&self, base: &str, f: &mut dyn FnMut(&str, &Primitive)) {
        each_leaf(&self.root, base, 1, &mut |path, n| {
            if let Node::Primitive(p) = n {
                f(path, p)
            }
        });
    }

    /// Calls `f` with the path and material name of every leaf, primitive
    /// or shape (shared subtrees once per use).
    pub fn for_each_material(&self, base: &str, f: &mut dyn FnMut(&str, Option<&str>)) {
        each_leaf(&self.root, base, 1, &mut |path, n| match n {
            Node::Primitive(p) => f(path, p.material.as_deref()),
            Node::Shape(s) => f(path, s.material.as_deref()),
            _ => {}
        });
    }
}

fn each_leaf(n: &Node, path: &str, depth: usize, f: &mut dyn FnMut(&str, &Node)) {
    let mut buf = String::from(path);
    each_leaf_in(n, &mut buf, depth, f);
}

/// Appends `i` in decimal, without the formatting machinery: a path per
/// leaf of a million-leaf tree.
fn push_index(path: &mut String, i: usize) {
    let mut digits = [0u8; 20];
    let mut n = i;
    let mut k = digits.len();
    loop {
        k -= 1;
        digits[k] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    path.push_str(std::str::from_utf8(&digits[k..]).expect("ASCII digits"));
}

/// [`each_leaf`] with the path in one buffer, grown and cut back per child.
fn each_leaf_in(n: &Node, path: &mut String, depth: usize, f: &mut dyn FnMut(&str, &Node)) {
    if depth > MAX_DEPTH {
        return;
    }
    let len = path.len();
    match n {
        Node::Primitive(_) | Node::Shape(_) => f(path, n),
        Node::Transform { child, .. } | Node::Warp { child, .. } => {
            path.push_str(".child");
            each_leaf_in(child, path, depth + 1, f);
        }
        Node::Complement { child } => {
            path.push_str(".child");
            each_leaf_in(child, path, depth + 1, f);
        }
        _ => {
            for (i, c) in n.children().into_iter().enumerate() {
                path.push_str(".children[");
                push_index(path, i);
                path.push(']');
                each_leaf_in(c, path, depth + 1, f);
                path.truncate(len);
            }
        }
    }
    path.truncate(len);
}

fn validate_node(n: &Node, path: &str, depth: usize) -> Result<(), ModelError> {
    if depth > MAX_DEPTH {
        return Err(err(
            path,
            "",
            format!("nesting deeper than the limit of {MAX_DEPTH} levels"),
        ));
    }
    match n {
        Node::Primitive(p) => validate_primitive(p, path),
        Node::Shape(s) => validate_shape(&s.shape, &format!("{path}.shape")),
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Clip { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => {
            if let Node::SmoothUnion { n: e, .. } = n {
                finite(path, "n", *e)?;
                if *e < 1.0 {
                    return Err(err(
                        path,
                        "n",
                        format!("expected an exponent >= 1, got {e}"),
                    ));
                }
            }
            if children.is_empty() {
                return Err(err(
                    path,
                    "children",
                    format!("empty {}: expected at least one child", n.kind()),
                ));
            }
            let mut cp = String::with_capacity(path.len() + 16);
            for (i, c) in children.iter().enumerate() {
                cp.clear();
                cp.push_str(path);
                cp.push_str(".children[");
                push_index(&mut cp, i);
                cp.push(']');
                validate_node(c, &cp, depth + 1)?;
            }
            Ok(())
        }
        Node::Transform { transform, child } => {
            let tp = format!("{path}.transform");
            if let Some(m) = transform.matrix {
                if m.iter().any(|v| !v.is_finite()) {
                    return Err(err(&tp, "matrix", "expected finite matrix entries"));
                }
                let d = crate::Transform::default();
                if transform.translate != d.translate
                    || transform.rotate != d.rotate
                    || transform.scale != d.scale
                {
                    return Err(err(
                        &tp,
                        "matrix",
                        "give either matrix or translate/rotate/scale, not both",
                    ));
                }
            }
            finite3(&tp, "translate", transform.translate)?;
            finite3(&tp, "rotate", transform.rotate)?;
            finite3(&tp, "scale", transform.scale)?;
            let a = transform.to_affine();
            let det = a.matrix3.determinant();
            let size = a
                .matrix3
                .to_cols_array()
                .iter()
                .map(|v| v.abs())
                .fold(0.0, f64::max);
            if det.abs() <= 1e-12 * size * size * size {
                return Err(err(
                    &tp,
                    "",
                    format!("singular transform (determinant {det:e}): expected an invertible map"),
                ));
            }
            validate_node(child, &format!("{path}.child"), depth + 1)
        }
        Node::Complement { child } => validate_node(child, &format!("{path}.child"), depth + 1),
        Node::Warp { warp, child } => {
            if let Some(m) = warp.parameter_error() {
                return Err(err(path, "warp", m));
            }
            validate_node(child, &format!("{path}.child"), depth + 1)
        }
    }
}

fn validate_shape(s: &Shape, path: &str) -> Result<(), ModelError> {
    match *s {
        Shape::Quadric { quadric, ref clip } => {
            if let Some(m) = quadric.parameter_error() {
                return Err(err(path, "quadric", m));
            }
            clip_box(path, clip)
        }
        Shape::Mesh(ref m) => m.check().map_err(|e| err(path, e.field, e.message)),
        crate::shape::leaf_variants!() => {
            let l = s.leaf().expect("a leaf");
            let b = l.bounds();
            if b.min.is_nan() || b.max.is_nan() {
                return Err(err(
                    path,
                    "",
                    format!("the leaf `{}` gives bounds with NaN: {b:?}", l.name()),
                ));
            }
            match l.parameter_error() {
                Some((field, message)) => Err(err(path, field, message)),
                None => Ok(()),
            }
        }
        Shape::Function(ref f) => {
            f.compile().map_err(|e| function_error(path, e))?;
            clip_box(path, &f.clip())?;
            if !f.time().is_finite() {
                return Err(err(
                    path,
                    "time",
                    format!("expected a finite time, got {}", f.time()),
                ));
            }
            Ok(())
        }
        Shape::Polynomial {
            ref terms,
            ref clip,
        } => {
            if let Some(m) = crate::algebraic::poly_parameter_error(terms) {
                return Err(err(path, "terms", m));
            }
            clip_box(path, clip)
        }
        Shape::Sphere { center, radius } => {
            finite3(path, "center", center)?;
            positive(path, "radius", radius)
        }
        Shape::Box { min, max } => {
            finite3(path, "min", min)?;
            finite3(path, "max", max)?;
            if !min.cmplt(max).all() {
                return Err(err(
                    path,
                    "max",
                    format!("expected max > min on every axis, got min {min} and max {max}"),
                ));
            }
            Ok(())
        }
        Shape::Cylinder { base, cap, radius } => {
            finite3(path, "base", base)?;
            finite3(path, "cap", cap)?;
            positive(path, "radius", radius)?;
            distinct(path, base, cap)
        }
        Shape::Cone {
            base,
            base_radius,
            cap,
            cap_radius,
        } => {
            finite3(path, "base", base)?;
            finite3(path, "cap", cap)?;
            for (f, r) in [("base_radius", base_radius), ("cap_radius", cap_radius)] {
                finite(path, f, r)?;
                if r < 0.0 {
                    return Err(err(path, f, format!("expected a radius >= 0, got {r}")));
                }
            }
            if base_radius.max(cap_radius) <= 0.0 {
                return Err(err(path, "base_radius", "expected one radius > 0"));
            }
            distinct(path, base, cap)
        }
        Shape::Torus { major, minor } => {
            finite(path, "major", major)?;
            if major < 0.0 {
                return Err(err(
                    path,
                    "major",
                    format!("expected a radius >= 0, got {major}"),
                ));
            }
            positive(path, "minor", minor)
        }
        Shape::Plane { normal, offset } => {
            finite3(path, "normal", normal)?;
            finite(path, "offset", offset)?;
            if normal.length_squared() == 0.0 {
                return Err(err(path, "normal", "expected a non-zero normal"));
            }
            Ok(())
        }
        Shape::SuperToroid { major, minor, e, n } => {
            finite(path, "major", major)?;
            if major < 0.0 {
                return Err(err(
                    path,
                    "major",
                    format!("expected a radius >= 0, got {major}"),
                ));
            }
            positive(path, "minor", minor)?;
            exponents(path, e, n)
        }
        Shape::SuperHyperboloid { e, n, ref clip, .. } => {
            exponents(path, e, n)?;
            clip_box(path, clip)
        }
        Shape::Superellipsoid { e, n } | Shape::RatioEllipsoid { e, n } => exponents(path, e, n),
        Shape::Mandelbulb { power, iterations } => {
            finite(path, "power", power)?;
            if !(2.0..=16.0).contains(&power) {
                return Err(err(
                    path,
                    "power",
                    format!("expected a power in [2, 16], got {power}"),
                ));
            }
            depth(path, iterations)
        }
        Shape::Julia { c, iterations } => {
            if c.iter().any(|v| !v.is_finite()) {
                return Err(err(
                    path,
                    "c",
                    format!("expected finite components, got {c:?}"),
                ));
            }
            depth(path, iterations)
        }
    }
}

fn depth(path: &str, iterations: u32) -> Result<(), ModelError> {
    if !(1..=crate::MAX_FRACTAL_ITERATIONS).contains(&iterations) {
        return Err(err(
            path,
            "iterations",
            format!(
                "expected an iteration depth from 1 to {}, got {iterations}",
                crate::MAX_FRACTAL_ITERATIONS
            ),
        ));
    }
    Ok(())
}

fn exponents(path: &str, e: f64, n: f64) -> Result<(), ModelError> {
    for (f, v) in [("e", e), ("n", n)] {
        positive(path, f, v)?;
        // Beyond these the powers 2/e, 2/n under- or overflow.
        if !(1e-3..=1e3).contains(&v) {
            return Err(err(
                path,
                f,
                format!("expected an exponent in [0.001, 1000], got {v}"),
            ));
        }
    }
    Ok(())
}

fn function_error(path: &str, e: &crate::FunctionError) -> ModelError {
    use crate::FunctionPart;
    let (field, at) = match &e.part {
        FunctionPart::Expr => ("expr".to_string(), Some(e.at)),
        FunctionPart::Function(i) => (format!("functions[{i}]"), Some(e.at)),
        FunctionPart::Param(name) => (format!("params.{name}"), None),
    };
    ModelError {
        at,
        ..err(path, &field, e.message.clone())
    }
}

fn clip_box(path: &str, clip: &Option<crate::Aabb>) -> Result<(), ModelError> {
    match clip {
        Some(b) if !(b.min.is_finite() && b.max.is_finite() && b.min.cmplt(b.max).all()) => {
            Err(err(
                path,
                "clip",
                format!("expected a finite box with min < max, got {b:?}"),
            ))
        }
        _ => Ok(()),
    }
}

fn distinct(path: &str, base: DVec3, cap: DVec3) -> Result<(), ModelError> {
    if (cap - base).length() <= 1e-12 * (1.0 + base.abs().max_element()) {
        return Err(err(
            path,
            "cap",
            "expected cap apart from base: the axis has zero length",
        ));
    }
    Ok(())
}

fn validate_primitive(p: &Primitive, path: &str) -> Result<(), ModelError> {
    positive(path, "radius", p.radius)?;
    if p.radius < MIN_RADIUS {
        return Err(err(
            path,
            "radius",
            format!(
                "expected a radius of at least {MIN_RADIUS:e}, got {}",
                p.radius
            ),
        ));
    }
    finite(path, "strength", p.strength)?;
    if let Some(m) = p.potential.parameter_error() {
        return Err(err(path, "potential", m));
    }
    // Paths are built only for an error: a million primitives pay no
    // formatting.
    match &p.skeleton {
        Skeleton::Point { center } => finite3(path, "skeleton.center", *center),
        Skeleton::Segment { a, b } => {
            finite3(path, "skeleton.a", *a)?;
            finite3(path, "skeleton.b", *b)
        }
        Skeleton::Triangle { a, b, c } => {
            finite3(path, "skeleton.a", *a)?;
            finite3(path, "skeleton.b", *b)?;
            finite3(path, "skeleton.c", *c)?;
            let area2 = (*b - *a).cross(*c - *a).length();
            let scale = (*b - *a).length_squared().max((*c - *a).length_squared());
            if area2 <= 1e-12 * scale {
                return Err(err(
                    path,
                    "skeleton",
                    "degenerate triangle: its corners are collinear",
                ));
            }
            Ok(())
        }
        Skeleton::Polygon { vertices } => validate_polygon(&format!("{path}.skeleton"), vertices),
        Skeleton::Disc {
            center,
            normal,
            radius,
        }
        | Skeleton::Circle {
            center,
            normal,
            radius,
        } => {
            finite3(path, "skeleton.center", *center)?;
            nonzero(path, "skeleton.normal", *normal)?;
            positive(path, "skeleton.radius", *radius)
        }
        Skeleton::Ellipsoid { center, axes } => {
            finite3(path, "skeleton.center", *center)?;
            finite3(path, "skeleton.axes", *axes)?;
            if axes.min_element() <= 0.0 {
                return Err(err(
                    path,
                    "skeleton.axes",
                    format!("expected every axis > 0, got {axes}"),
                ));
            }
            Ok(())
        }
        Skeleton::Plane { point, normal } => {
            finite3(path, "skeleton.point", *point)?;
            nonzero(path, "skeleton.normal", *normal)
        }
        Skeleton::Box { min, max } => {
            finite3(path, "skeleton.min", *min)?;
            finite3(path, "skeleton.max", *max)?;
            if min.cmpgt(*max).any() {
                return Err(err(
                    path,
                    "skeleton.max",
                    format!("expected max >= min, got min {min}, max {max}"),
                ));
            }
            Ok(())
        }
    }
}

fn nonzero(path: &str, field: &str, v: DVec3) -> Result<(), ModelError> {
    finite3(path, field, v)?;
    if v.length_squared() > 0.0 {
        Ok(())
    } else {
        Err(err(path, field, "expected a non-zero vector"))
    }
}

fn validate_polygon(sp: &str, v: &[DVec3]) -> Result<(), ModelError> {
    if v.len() < 3 {
        return Err(err(
            sp,
            "vertices",
            format!("expected at least 3 vertices, got {}", v.len()),
        ));
    }
    for (i, p) in v.iter().enumerate() {
        finite3(sp, &format!("vertices[{i}]"), *p)?;
    }
    let n = crate::skeleton::polygon_normal(v);
    let size = Aabb::from_points(v.iter().copied()).size().max_element();
    if n.length() <= 1e-12 * size * size {
        return Err(err(sp, "vertices", "degenerate polygon: zero area"));
    }
    let n = n.normalize();
    for (i, p) in v.iter().enumerate() {
        if n.dot(*p - v[0]).abs() > 1e-9 * size {
            return Err(err(sp, &format!("vertices[{i}]"), "polygon is not planar"));
        }
        let a = v[(i + 1) % v.len()] - *p;
        let b = v[(i + 2) % v.len()] - v[(i + 1) % v.len()];
        if a.cross(b).dot(n) < -1e-12 * size * size {
            return Err(err(
                sp,
                &format!("vertices[{}]", (i + 1) % v.len()),
                "polygon is not convex",
            ));
        }
    }
    Ok(())
}

use crate::Aabb;
