//! Scene-level checks on top of the tree's own: camera, lights,
//! materials, mesh settings, and that every named material exists.

use crate::Scene;
use blobtree_field::{BlobTree, ModelError};
use blobtree_mesh::MAX_RESOLUTION;
use blobtree_trace::Light;
use glam::DVec3;

fn bad(path: impl Into<String>, message: impl Into<String>) -> ModelError {
    ModelError {
        path: path.into(),
        message: message.into(),
        at: None,
    }
}

fn finite3(path: &str, v: DVec3) -> Result<(), ModelError> {
    ModelError::finite3(path, v)
}

fn in_range(path: &str, v: f64, lo: f64, hi: f64) -> Result<(), ModelError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(bad(
            path,
            format!("expected a number in [{lo}, {hi}], got {v}"),
        ))
    }
}

pub(crate) fn validate(s: &Scene) -> Result<(), ModelError> {
    if !s.iso.is_finite() {
        return Err(bad(
            "iso",
            format!("expected a finite number, got {}", s.iso),
        ));
    }
    let c = &s.camera;
    finite3("camera.position", c.position)?;
    finite3("camera.look_at", c.look_at)?;
    finite3("camera.up", c.up)?;
    let fwd = c.look_at - c.position;
    if fwd.length_squared() == 0.0 {
        return Err(bad(
            "camera.look_at",
            "expected a point other than camera.position",
        ));
    }
    if fwd.normalize().cross(c.up.normalize_or_zero()).length() < 1e-9 {
        return Err(bad(
            "camera.up",
            "expected a direction not parallel to the view direction",
        ));
    }
    if let Some(a) = c.aspect {
        // A ratio beyond this makes rays whose directions underflow
        // (a .pov `right` of length 1e-320, say).
        if !(a.is_finite() && (1e-6..=1e6).contains(&a)) {
            return Err(bad(
                "camera.aspect",
                format!("expected a width : height ratio in [1e-6, 1e6], got {a}"),
            ));
        }
    }
    if !(c.fov.is_finite() && c.fov > 0.0 && c.fov < 180.0) {
        return Err(bad(
            "camera.fov",
            format!("expected degrees in (0, 180), got {}", c.fov),
        ));
    }
    for (i, l) in s.lights.iter().enumerate() {
        let p = format!("lights[{i}]");
        match l {
            Light::Point {
                position, color, ..
            } => {
                finite3(&format!("{p}.position"), *position)?;
                any_colour(&format!("{p}.color"), *color)?;
            }
            Light::Spot {
                position,
                point_at,
                radius,
                falloff,
                tightness,
                color,
                ..
            } => {
                finite3(&format!("{p}.position"), *position)?;
                finite3(&format!("{p}.point_at"), *point_at)?;
                if (*point_at - *position).length_squared() == 0.0 {
                    return Err(bad(
                        format!("{p}.point_at"),
                        "expected a point other than the light's position",
                    ));
                }
                if !(*radius >= 0.0 && *falloff >= *radius && *falloff <= 180.0) {
                    return Err(bad(
                        format!("{p}.falloff"),
                        format!("expected 0 <= radius <= falloff <= 180 degrees, got radius {radius} and falloff {falloff}"),
                    ));
                }
                if !(tightness.is_finite() && *tightness >= 0.0) {
                    return Err(bad(
                        format!("{p}.tightness"),
                        format!("expected a tightness >= 0, got {tightness}"),
                    ));
                }
                any_colour(&format!("{p}.color"), *color)?;
            }
            Light::Directional {
                direction, color, ..
            } => {
                finite3(&format!("{p}.direction"), *direction)?;
                if direction.length_squared() == 0.0 {
                    return Err(bad(
                        format!("{p}.direction"),
                        "expected a non-zero direction",
                    ));
                }
                any_colour(&format!("{p}.color"), *color)?;
            }
        }
    }
    for (name, m) in &s.materials {
        let p = format!("materials.{name}");
        any_colour(&format!("{p}.color"), m.color)?;
        // A negative ambient darkens, as POV-Ray's does.
        in_range(&format!("{p}.ambient"), m.ambient, -100.0, 100.0)?;
        for (f, v) in [("diffuse", m.diffuse), ("specular", m.specular)] {
            in_range(&format!("{p}.{f}"), v, 0.0, 100.0)?;
        }
        if !(m.shininess.is_finite() && m.shininess > 0.0) {
            return Err(bad(
                format!("{p}.shininess"),
                format!("expected a value > 0, got {}", m.shininess),
            ));
        }
        in_range(&format!("{p}.reflection"), m.reflection, 0.0, 1.0)?;
    }
    colour("background", s.background)?;
    if !(2..=MAX_RESOLUTION).contains(&s.mesh.resolution) {
        return Err(bad(
            "mesh.resolution",
            format!(
                "expected 2 to {MAX_RESOLUTION} samples per axis, got {}",
                s.mesh.resolution
            ),
        ));
    }
    if let Some(b) = &s.mesh.bounds {
        if !b.is_finite() || b.min.cmpge(b.max).any() {
            return Err(bad(
                "mesh.bounds",
                format!("expected finite bounds with min < max, got {b:?}"),
            ));
        }
    }
    // The tree itself, then the names it uses.
    let tree = BlobTree {
        root: s.tree.clone(),
        iso: s.iso,
    };
    tree.validate_at("tree")?;
    let mut missing = None;
    tree.for_each_material("tree", &mut |path, material| {
        if missing.is_none() {
            if let Some(m) = material {
                if !s.materials.contains_key(m) {
                    let known: Vec<&str> = s.materials.keys().map(|k| k.as_str()).collect();
                    missing = Some(bad(
                        format!("{path}.material"),
                        format!(
                            "unknown material `{m}`; expected one of: {}",
                            known.join(", ")
                        ),
                    ));
                }
            }
        }
    });
    missing.map_or(Ok(()), Err)?;
    crate::animation::validate(s)
}

/// A light's or a material's colour: any finite value (POV-Ray's negative
/// lights take light away; a pigment may be brighter than white).
fn any_colour(path: &str, c: DVec3) -> Result<(), ModelError> {
    if c.is_finite() {
        Ok(())
    } else {
        Err(bad(
            path,
            format!("expected a colour with finite components, got {c}"),
        ))
    }
}

fn colour(path: &str, c: DVec3) -> Result<(), ModelError> {
    if c.is_finite() && c.min_element() >= 0.0 {
        Ok(())
    } else {
        Err(bad(
            path,
            format!("expected a colour with finite components >= 0, got {c}"),
        ))
    }
}
