//! Time in a scene: tracks of keys that drive any number or vector of the
//! scene by its path (`tree.children[0].skeleton.center`, `iso`,
//! `camera.position`, `materials.red.color`), the way Blender's F-curves
//! name a data path. A static scene has no `animation` and is exactly what
//! it was; [`Scene::at`] gives the static scene at a time.

use crate::Scene;
use blobtree_field::{ModelError, Node, Shape, ShapeLeaf};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::sync::Arc;

/// The most frames a scene may state (a day at 120 fps is 10 million).
pub const MAX_FRAMES: u64 = 10_000_000;

/// How a scene moves over time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Animation {
    /// Frames per second.
    #[serde(default = "default_fps")]
    pub fps: f64,
    /// Length in seconds; the frame count is `round(duration · fps)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// The frame count, instead of a duration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames: Option<u64>,
    /// What moves.
    #[serde(default)]
    pub tracks: Vec<Track>,
}

fn default_fps() -> f64 {
    24.0
}

/// Keys for one value of the scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Track {
    /// The value's path in the scene, as errors name it.
    pub target: String,
    /// Between keys.
    #[serde(default)]
    pub interpolation: Interpolation,
    /// In increasing time.
    pub keys: Vec<Key>,
}

/// A value at a time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Key {
    /// Seconds.
    pub time: f64,
    /// A number or a vector, like the target.
    pub value: KeyValue,
}

/// A keyed number or vector.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum KeyValue {
    /// For a number (a radius, a strength, iso).
    Number(f64),
    /// For a vector or a colour.
    Vector(DVec3),
}

impl KeyValue {
    fn vector(self) -> DVec3 {
        match self {
            KeyValue::Number(x) => DVec3::splat(x),
            KeyValue::Vector(v) => v,
        }
    }

    fn like(self, v: DVec3) -> KeyValue {
        match self {
            KeyValue::Number(_) => KeyValue::Number(v.x),
            KeyValue::Vector(_) => KeyValue::Vector(v),
        }
    }

    fn kind(self) -> &'static str {
        match self {
            KeyValue::Number(_) => "a number",
            KeyValue::Vector(_) => "a vector",
        }
    }
}

/// How a track moves between its keys.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interpolation {
    /// Holds each key's value until the next key.
    Step,
    /// Straight lines between keys.
    #[default]
    Linear,
    /// A cubic Hermite curve through the keys with Catmull–Rom tangents
    /// (for uneven key times, the slope between the neighbours), one-sided
    /// at the ends: smooth motion, which may overshoot between keys.
    Smooth,
}

impl Track {
    /// The track's value at `t`; before the first key and after the last it
    /// holds the end keys' values. `None` without keys or for a time that
    /// is not finite.
    pub fn sample(&self, t: f64) -> Option<KeyValue> {
        let k = &self.keys;
        let first = *k.first()?;
        if !t.is_finite() {
            return None;
        }
        Some(self.sample_within(t, first))
    }

    fn sample_within(&self, t: f64, first: Key) -> KeyValue {
        let k = &self.keys;
        if k.len() == 1 || t <= first.time {
            return first.value;
        }
        let last = k[k.len() - 1];
        if t >= last.time {
            return last.value;
        }
        // The segment [k[i], k[i + 1]] that holds t (keys out of order, in a
        // scene built in code, give some segment, and validation refuses
        // the result).
        let i = k
            .partition_point(|key| key.time <= t)
            .saturating_sub(1)
            .min(k.len() - 2);
        let (a, b) = (k[i], k[i + 1]);
        let h = b.time - a.time;
        let s = (t - a.time) / h;
        let (p0, p1) = (a.value.vector(), b.value.vector());
        let v = match self.interpolation {
            Interpolation::Step => p0,
            Interpolation::Linear => p0 + (p1 - p0) * s,
            Interpolation::Smooth => {
                let slope = |j: usize| -> DVec3 {
                    let lo = j.saturating_sub(1);
                    let hi = (j + 1).min(k.len() - 1);
                    (k[hi].value.vector() - k[lo].value.vector()) / (k[hi].time - k[lo].time)
                };
                let (m0, m1) = (slope(i) * h, slope(i + 1) * h);
                let (s2, s3) = (s * s, s * s * s);
                p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
                    + m0 * (s3 - 2.0 * s2 + s)
                    + p1 * (-2.0 * s3 + 3.0 * s2)
                    + m1 * (s3 - s2)
            }
        };
        a.value.like(v)
    }
}

impl Animation {
    /// Frames in the whole animation: `frames`, else `round(duration · fps)`,
    /// else enough to reach the last key; at least 1.
    pub fn frame_count(&self) -> u64 {
        if let Some(n) = self.frames {
            return n.max(1);
        }
        let seconds = self.duration.unwrap_or_else(|| {
            self.tracks
                .iter()
                .filter_map(|t| t.keys.last().map(|k| k.time))
                .fold(0.0, f64::max)
        });
        ((seconds * self.fps).round() as u64 + u64::from(self.duration.is_none())).max(1)
    }

    /// The time of frame `i`, in seconds.
    pub fn time_of(&self, frame: u64) -> f64 {
        frame as f64 / self.fps
    }
}

impl Scene {
    /// The frame count: 1 for a static scene.
    pub fn frame_count(&self) -> u64 {
        self.animation.as_ref().map_or(1, Animation::frame_count)
    }

    /// The time of frame `i`, in seconds (0 for a static scene).
    pub fn time_of(&self, frame: u64) -> f64 {
        self.animation.as_ref().map_or(0.0, |a| a.time_of(frame))
    }

    /// The static scene at time `t` (seconds): every track's value set at
    /// its target, and no animation left. The result is validated like a
    /// scene file, so a smooth curve that overshoots into a negative radius
    /// is an error naming the value and the time.
    ///
    /// ```
    /// use blobtree_field::glam::DVec3;
    /// use blobtree_field::Field;
    /// use blobtree_scene::{parse, Format};
    ///
    /// // Two blobs that meet at t = 2 s.
    /// let text = r#"(
    ///     camera: (position: (0, 0, 9), look_at: (0, 0, 0), up: (0, 1, 0), fov: 45.0),
    ///     iso: 0.5,
    ///     tree: Blend(children: [
    ///         Primitive(skeleton: Point(center: (-2.2, 0, 0)), potential: Quartic, radius: 1.8, strength: 1.0),
    ///         Primitive(skeleton: Point(center: (2.2, 0, 0)), potential: Quartic, radius: 1.8, strength: 1.0),
    ///     ]),
    ///     animation: (fps: 30.0, duration: 4.0, tracks: [
    ///         (target: "tree.children[0].skeleton.center", keys: [
    ///             (time: 0.0, value: (-2.2, 0, 0)), (time: 2.0, value: (-0.5, 0, 0)),
    ///         ]),
    ///     ]),
    /// )"#;
    /// let scene = parse(text, Format::Ron, "merge.ron")?;
    /// assert_eq!(scene.frame_count(), 120);
    /// let field_at = |t: f64| Field::compile(&scene.at(t).unwrap().blob_tree()).unwrap();
    /// let between = DVec3::new(-0.5, 0.0, 0.0);
    /// assert!(field_at(0.0).value(between) < 0.5, "apart at the start");
    /// assert!(field_at(2.0).value(between) > 0.5, "inside the moved blob at 2 s");
    /// // The static scene has no animation left.
    /// assert_eq!(scene.at(2.0)?.frame_count(), 1);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn at(&self, t: f64) -> Result<Scene, ModelError> {
        if self.animation.is_none() {
            return Ok(self.clone());
        }
        if !t.is_finite() {
            return Err(bad("animation", format!("expected a finite time, got {t}")));
        }
        let mut s = self.keyed(t)?;
        // Function leaves read the time as `t`.
        set_time(&mut s.tree, t);
        Ok(s)
    }

    /// The scene with every track's value at `t`.
    fn keyed(&self, t: f64) -> Result<Scene, ModelError> {
        let Some(anim) = &self.animation else {
            return Ok(self.clone());
        };
        if anim.tracks.is_empty() {
            let mut s = self.clone();
            s.animation = None;
            return Ok(s);
        }
        // The snapshot goes through serde, which recurses: a tree built in
        // code deeper than any file allows is refused first.
        let depth = self.tree.depth();
        if depth > blobtree_field::MAX_DEPTH {
            return Err(bad(
                "tree",
                format!(
                    "nesting deeper than the limit of {} levels",
                    blobtree_field::MAX_DEPTH
                ),
            ));
        }
        let mut base = self.clone();
        base.animation = None;
        let mut v = serde_json::to_value(&base).map_err(|e| bad("", e.to_string()))?;
        for (i, track) in anim.tracks.iter().enumerate() {
            let Some(value) = track.sample(t) else {
                return Err(bad(
                    format!("animation.tracks[{i}].keys"),
                    "expected at least one key",
                ));
            };
            let slot = find(&mut v, &track.target).ok_or_else(|| {
                bad(
                    format!("animation.tracks[{i}].target"),
                    format!("the scene has no number or vector at `{}`", track.target),
                )
            })?;
            *slot = match value {
                KeyValue::Number(x) => Value::from(x),
                KeyValue::Vector(p) => Value::from(vec![p.x, p.y, p.z]),
            };
        }
        let mut s: Scene =
            serde_json::from_value(v).map_err(|e| bad("animation", e.to_string()))?;
        crate::meshes::carry_over(&mut s.tree, &self.tree);
        crate::validate::validate(&s).map_err(|e| ModelError {
            message: format!("{} (at t = {t} s)", e.message),
            ..e
        })?;
        Ok(s)
    }
}

/// Sets `t` on every function leaf; subtrees without one are left shared.
fn set_time(n: &mut Node, t: f64) {
    match n {
        Node::Shape(ShapeLeaf {
            shape: Shape::Function(f),
            ..
        }) => *f = f.clone().at_time(t),
        Node::Primitive(_) | Node::Shape(_) => {}
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Clip { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => children.iter_mut().for_each(|c| set_time(c, t)),
        Node::Complement { child } => set_time(child, t),
        Node::Transform { child, .. } | Node::Warp { child, .. } => {
            if has_function(child) {
                set_time(Arc::make_mut(child), t);
            }
        }
    }
}

fn has_function(n: &Node) -> bool {
    match n {
        Node::Shape(l) => matches!(l.shape, Shape::Function(_)),
        _ => n.children().into_iter().any(has_function),
    }
}

fn bad(path: impl Into<String>, message: impl Into<String>) -> ModelError {
    ModelError {
        path: path.into(),
        message: message.into(),
        at: None,
    }
}

/// The value at `path` in a serialized scene, where `path` names fields and
/// list indices as errors do; enum variants (`{"Blend": {...}}`) are passed
/// through, since paths do not name them.
fn find<'a>(v: &'a mut Value, path: &str) -> Option<&'a mut Value> {
    let mut cur = v;
    for part in path.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !name.is_empty() {
            cur = field(cur, name)?;
        }
        while let Some(end) = rest.find(']') {
            let i: usize = rest.get(1..end)?.parse().ok()?;
            cur = through_variants(cur).as_array_mut()?.get_mut(i)?;
            rest = &rest[end + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    let ok = match &*cur {
        Value::Number(_) => true,
        Value::Array(a) => a.len() == 3 && a.iter().all(Value::is_number),
        _ => false,
    };
    ok.then_some(cur)
}

fn field<'a>(v: &'a mut Value, name: &str) -> Option<&'a mut Value> {
    let v = through_variants_to(v, name);
    v.as_object_mut()?.get_mut(name)
}

/// Steps into one-key objects (enum variants) until `name` is a key.
fn through_variants_to<'a>(mut v: &'a mut Value, name: &str) -> &'a mut Value {
    loop {
        let step = matches!(&*v, Value::Object(o) if !o.contains_key(name) && o.len() == 1);
        if !step {
            return v;
        }
        v = v
            .as_object_mut()
            .and_then(|o| o.values_mut().next())
            .expect("a one-key object");
    }
}

/// Steps into one-key objects until a list.
fn through_variants(mut v: &mut Value) -> &mut Value {
    while matches!(&*v, Value::Object(o) if o.len() == 1) {
        v = v
            .as_object_mut()
            .and_then(|o| o.values_mut().next())
            .expect("a one-key object");
    }
    v
}

/// Checks an animation against its scene: rates and counts, key times and
/// values, and that every target exists and has the keys' type.
pub(crate) fn validate(s: &Scene) -> Result<(), ModelError> {
    let Some(a) = &s.animation else {
        return Ok(());
    };
    if !(a.fps.is_finite() && a.fps > 0.0 && a.fps <= 1e6) {
        return Err(bad(
            "animation.fps",
            format!("expected frames per second in (0, 1e6], got {}", a.fps),
        ));
    }
    if let Some(d) = a.duration {
        if !(d.is_finite() && d > 0.0) || d * a.fps > MAX_FRAMES as f64 {
            return Err(bad(
                "animation.duration",
                format!("expected seconds > 0 and at most {MAX_FRAMES} frames, got {d}"),
            ));
        }
        if a.frames.is_some() {
            return Err(bad(
                "animation.frames",
                "give either duration or frames, not both",
            ));
        }
    }
    if let Some(n) = a.frames {
        if n == 0 || n > MAX_FRAMES {
            return Err(bad(
                "animation.frames",
                format!("expected 1 to {MAX_FRAMES} frames, got {n}"),
            ));
        }
    }
    let mut base = s.clone();
    base.animation = None;
    let mut v = serde_json::to_value(&base).map_err(|e| bad("", e.to_string()))?;
    for (i, track) in a.tracks.iter().enumerate() {
        let p = format!("animation.tracks[{i}]");
        let Some(slot) = find(&mut v, &track.target) else {
            return Err(bad(
                format!("{p}.target"),
                format!(
                    "the scene has no number or vector at `{}`: expected a path such as `iso` or `tree.children[0].radius`",
                    track.target
                ),
            ));
        };
        let want = if slot.is_number() {
            "a number"
        } else {
            "a vector"
        };
        if track.keys.is_empty() {
            return Err(bad(format!("{p}.keys"), "expected at least one key"));
        }
        let mut prev = f64::NEG_INFINITY;
        for (j, k) in track.keys.iter().enumerate() {
            let kp = format!("{p}.keys[{j}]");
            if !k.time.is_finite() || k.time <= prev {
                return Err(bad(
                    format!("{kp}.time"),
                    format!(
                        "expected a finite time after the previous key's {prev}, got {}",
                        k.time
                    ),
                ));
            }
            prev = k.time;
            if k.value.kind() != want {
                return Err(bad(
                    format!("{kp}.value"),
                    format!(
                        "expected {want}, as at `{}`, got {}",
                        track.target,
                        k.value.kind()
                    ),
                ));
            }
            ModelError::finite3(&format!("{kp}.value"), k.value.vector())?;
        }
    }
    // Each key's value in place: a negative radius key is refused here,
    // located at the key.
    for (i, track) in a.tracks.iter().enumerate() {
        for (j, k) in track.keys.iter().enumerate() {
            let mut one = s.clone();
            let anim = one.animation.as_mut().expect("animated");
            anim.tracks = vec![Track {
                target: track.target.clone(),
                interpolation: Interpolation::Step,
                keys: vec![*k],
            }];
            if let Err(e) = one.at(k.time) {
                return Err(bad(
                    format!("animation.tracks[{i}].keys[{j}].value"),
                    format!("at `{}`: {}", e.path, e.message),
                ));
            }
        }
    }
    Ok(())
}
