//! Lights and Blinn-Phong materials.

use glam::DVec3;

/// A light source.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Light {
    /// A point light (no attenuation).
    Point {
        /// Position.
        position: DVec3,
        /// Linear RGB intensity.
        #[cfg_attr(feature = "serde", serde(default = "white"))]
        color: DVec3,
        /// Casts no shadows (POV-Ray's `shadowless`): it lights every
        /// point it faces.
        #[cfg_attr(feature = "serde", serde(default))]
        shadowless: bool,
    },
    /// A spotlight: a point light shining in a cone, full within
    /// `radius` degrees of its axis, fading smoothly to nothing at
    /// `falloff` degrees, and narrowed by `cos^tightness`.
    Spot {
        /// Position.
        position: DVec3,
        /// The point the axis goes through.
        point_at: DVec3,
        /// Half-angle of the full cone, in degrees.
        radius: f64,
        /// Half-angle where the light ends, in degrees (≥ `radius`).
        falloff: f64,
        /// Exponent of the cosine narrowing the beam (0: none).
        #[cfg_attr(feature = "serde", serde(default))]
        tightness: f64,
        /// Linear RGB intensity.
        #[cfg_attr(feature = "serde", serde(default = "white"))]
        color: DVec3,
        /// Casts no shadows (POV-Ray's `shadowless`): it lights every
        /// point it faces.
        #[cfg_attr(feature = "serde", serde(default))]
        shadowless: bool,
    },
    /// A light at infinity.
    Directional {
        /// Direction the light travels in.
        direction: DVec3,
        /// Linear RGB intensity.
        #[cfg_attr(feature = "serde", serde(default = "white"))]
        color: DVec3,
        /// Casts no shadows (POV-Ray's `shadowless`): it lights every
        /// point it faces.
        #[cfg_attr(feature = "serde", serde(default))]
        shadowless: bool,
    },
}

#[cfg(feature = "serde")]
fn white() -> DVec3 {
    DVec3::ONE
}

impl Light {
    /// Whether the light casts no shadows.
    pub fn shadowless(&self) -> bool {
        match self {
            Light::Point { shadowless, .. }
            | Light::Spot { shadowless, .. }
            | Light::Directional { shadowless, .. } => *shadowless,
        }
    }

    /// The share of a spotlight at `position` reaching along the unit
    /// direction `to_point` (from the light to the point): 1 for other
    /// lights.
    pub fn spot_factor(&self, to_point: DVec3) -> f64 {
        let Light::Spot {
            position,
            point_at,
            radius,
            falloff,
            tightness,
            ..
        } = self
        else {
            return 1.0;
        };
        let axis = (*point_at - *position).normalize_or_zero();
        let cos = axis.dot(to_point);
        let (cos_r, cos_f) = (radius.to_radians().cos(), falloff.to_radians().cos());
        if cos <= cos_f {
            return 0.0;
        }
        let mut k = if *tightness > 0.0 {
            cos.max(0.0).powf(*tightness)
        } else {
            1.0
        };
        if cos < cos_r && cos_r > cos_f {
            let t = (cos - cos_f) / (cos_r - cos_f);
            k *= t * t * (3.0 - 2.0 * t);
        }
        k
    }
}

/// Surface properties: Blinn-Phong, and POV-Ray's finish (its Phong
/// highlight, brilliance, metallic highlights and added reflection).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Material {
    /// Linear RGB colour.
    pub color: DVec3,
    /// Ambient coefficient.
    pub ambient: f64,
    /// Diffuse coefficient.
    pub diffuse: f64,
    /// Specular coefficient.
    pub specular: f64,
    /// Specular exponent (> 0).
    pub shininess: f64,
    /// Mirror reflectance in [0, 1].
    pub reflection: f64,
    /// A pattern that colours the surface point by point instead of
    /// `color` (which stays the colour of consumers without positions).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub pigment: Option<Box<crate::Pigment>>,
    /// A pattern that tilts the shading normal (POV-Ray's `normal { }`).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub normal: Option<Box<crate::Normal>>,
    /// POV-Ray's Phong highlight: `phong · cos^phong_size` of the angle
    /// between the light and the view direction mirrored about the normal.
    pub phong: f64,
    /// The Phong highlight's exponent (POV-Ray's default 40).
    pub phong_size: f64,
    /// The diffuse term's exponent on the cosine (1: Lambert).
    pub brilliance: f64,
    /// How much highlights take the surface's colour (0: the light's).
    pub metallic: f64,
    /// How the reflected colour joins the rest.
    pub reflection_rule: ReflectionRule,
    /// The share of the light behind let through tinted by the colour
    /// (POV-Ray's filter; a pigment's own, where it has one, wins).
    pub filter: f64,
    /// The share of the light behind let through as it is (POV-Ray's
    /// transmit).
    pub transmit: f64,
    /// The index of refraction inside (POV-Ray's `interior { ior }`): 1
    /// lets light through unbent.
    pub ior: f64,
    /// Whole materials chosen point by point by a pattern (POV-Ray's
    /// `texture_map`); where set, it decides everything above.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub texture_map: Option<Box<TextureMap>>,
    /// Casts no shadow: shadow rays pass through (POV-Ray's `no_shadow`).
    pub no_shadow: bool,
    /// The layers beneath this one, nearest first (POV-Ray's layered
    /// textures): each shows through what the layers above it let
    /// through, lit by its own finish and normal.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Vec::is_empty"))]
    pub layers: Vec<Material>,
    /// A mirror whose strength changes with the angle (POV-Ray's
    /// `reflection { min, max ... }`); `reflection` is then its greatest.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub variable_reflection: Option<VariableReflection>,
    /// What a transparent surface mirrors is taken from what it lets
    /// through (POV-Ray's `conserve_energy`).
    pub conserve_energy: bool,
    /// How light fades on its way through the inside (POV-Ray's
    /// `fade_distance` and `fade_power`).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub fade: Option<Fade>,
}

/// POV-Ray's interior fading: over a way of length w inside, light keeps
/// `colour + (1 − colour) / (1 + (w / distance)^power)` per channel, or
/// `exp(−(1 − colour) w / distance)` where `power` is 1000 or more.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Fade {
    /// The distance at which half the light is left (at power 1) (> 0).
    pub distance: f64,
    /// How fast it fades.
    pub power: f64,
    /// The colour that is never taken (`fade_colour`).
    pub colour: DVec3,
}

impl Fade {
    /// What is left, per channel, of light that went `width` inside.
    pub fn kept(&self, width: f64) -> DVec3 {
        let w = width / self.distance;
        if self.power >= 1000.0 {
            (-(DVec3::ONE - self.colour) * w).exp()
        } else {
            self.colour + (DVec3::ONE - self.colour) / (1.0 + w.powf(self.power))
        }
    }
}

/// POV-Ray's variable reflection: from `min` facing the eye to the
/// material's `reflection` at grazing angles, by `(1 − cos)^falloff` or by
/// Fresnel's law at the interior's index, tinted towards the surface's
/// colour by `metallic`; the reflected colour is raised to `exponent`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct VariableReflection {
    /// The reflection facing the eye.
    pub min: f64,
    /// Fresnel's law instead of the falloff curve.
    pub fresnel: bool,
    /// The curve's exponent.
    pub falloff: f64,
    /// The power the reflected colour is raised to (POV-Ray's
    /// 1 / `exponent`).
    pub exponent: f64,
    /// How much the reflection takes the surface's colour.
    pub metallic: f64,
}

impl Default for VariableReflection {
    fn default() -> Self {
        VariableReflection {
            min: 0.0,
            fresnel: false,
            falloff: 1.0,
            exponent: 1.0,
            metallic: 0.0,
        }
    }
}

impl VariableReflection {
    /// The reflectivity, per channel, of a surface of colour `colour`
    /// whose greatest reflection is `max`, seen at `cos` (the cosine
    /// between the eye's ray and the normal facing it) across a change of
    /// index `ior` (inside over outside, as the ray goes).
    pub fn at(&self, max: f64, colour: DVec3, cos: f64, ior: f64) -> DVec3 {
        let frac = if self.fresnel {
            fresnel(cos, ior)
        } else if self.falloff != 1.0 {
            (1.0 - cos).powf(self.falloff)
        } else {
            1.0 - cos
        };
        let r = frac * max + (1.0 - frac) * self.min;
        DVec3::splat(r) * metallic_tint(self.metallic, colour, cos)
    }
}

/// The share of unpolarised light mirrored at incidence cosine `cos` into
/// a medium of relative index `n` (Fresnel's equations; 1 past the
/// critical angle).
pub fn fresnel(cos: f64, n: f64) -> f64 {
    let g2 = n * n + cos * cos - 1.0;
    if g2 <= 0.0 {
        return 1.0;
    }
    let g = g2.sqrt();
    let a = (g - cos) / (g + cos);
    let b = (cos * (g + cos) - 1.0) / (cos * (g - cos) + 1.0);
    (0.5 * a * a * (1.0 + b * b)).clamp(0.0, 1.0)
}

/// POV-Ray's empirical metallic tint: 1 towards `colour` by `metallic`,
/// less so at grazing angles (cosine `cos` between normal and light or
/// eye).
fn metallic_tint(metallic: f64, colour: DVec3, cos: f64) -> DVec3 {
    if metallic <= 0.0 {
        return DVec3::ONE;
    }
    let x = cos.clamp(-1.0, 1.0).acos().abs() / std::f64::consts::FRAC_PI_2;
    let f = (0.014567225 / ((x - 1.12) * (x - 1.12)) - 0.011612903).clamp(0.0, 1.0);
    DVec3::ONE + metallic * (1.0 - f) * (colour - DVec3::ONE)
}

/// POV-Ray's `texture_map`: a pattern's value picks a material from the
/// entries, blending the two it falls between. The blend mixes the
/// materials' colours and coefficients, where POV-Ray mixes the two
/// shaded colours: the same on the entries, and close between them.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct TextureMap {
    /// The pattern.
    pub place: crate::Placed,
    /// (value, material), in increasing value.
    pub entries: Vec<(f64, Material)>,
}

impl TextureMap {
    /// The material at world point `p` of a surface whose outward normal
    /// there is `n`.
    pub fn at(&self, p: DVec3, n: DVec3) -> Material {
        let v = self.place.value_on(p, n);
        let (i, j, t) = if self.place.pattern.is_discrete() {
            let i = (v as usize).min(self.entries.len().saturating_sub(1));
            (i, i, 0.0)
        } else {
            match crate::pigment::search(self.entries.len(), v, |k| self.entries[k].0) {
                Some(f) => f,
                None => return Material::default(),
            }
        };
        let a = self.entries[i].1.at(p, n);
        if i == j || t == 0.0 {
            return a;
        }
        let b = self.entries[j].1.at(p, n);
        Material::mix(&[(1.0 - t, &a), (t, &b)])
    }

    /// Moves the pattern and every entry's patterns by `inv` (the inverse
    /// of a transform applied after them).
    pub fn move_by(&mut self, inv: &glam::DAffine3) {
        self.place.to_pattern *= *inv;
        self.entries.iter_mut().for_each(|e| e.1.move_patterns(inv));
    }
}

/// How a surface's reflection joins its own colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ReflectionRule {
    /// A blend: `(1 − r) · colour + r · reflected`, a mirror's share taken
    /// from the rest.
    #[default]
    Blend,
    /// Added: `colour + r · reflected`, as POV-Ray adds it (its
    /// `conserve_energy` changes only what a transparent surface lets
    /// through).
    Add,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            color: DVec3::splat(0.8),
            ambient: 0.1,
            diffuse: 0.9,
            specular: 0.0,
            shininess: 32.0,
            reflection: 0.0,
            pigment: None,
            normal: None,
            phong: 0.0,
            phong_size: 40.0,
            brilliance: 1.0,
            metallic: 0.0,
            reflection_rule: ReflectionRule::Blend,
            filter: 0.0,
            transmit: 0.0,
            ior: 1.0,
            texture_map: None,
            no_shadow: false,
            layers: Vec::new(),
            variable_reflection: None,
            conserve_energy: false,
            fade: None,
        }
    }
}

impl Material {
    /// Whether the material may let light through (its own or its
    /// pigment's filter or transmit).
    pub fn may_let_through(&self) -> bool {
        self.filter > 0.0
            || self.transmit > 0.0
            || self.pigment.as_ref().is_some_and(|p| p.may_let_through())
            || self
                .texture_map
                .as_ref()
                .is_some_and(|t| t.entries.iter().any(|(_, m)| m.may_let_through()))
    }

    /// Whether the surface mirrors anything (at some angle).
    pub fn mirrors(&self) -> bool {
        self.reflection > 0.0 || self.variable_reflection.is_some_and(|v| v.min > 0.0)
    }

    /// What light from behind comes through all the layers, per channel:
    /// the product of each layer's [`Material::let_through`].
    pub fn let_through_layers(&self) -> DVec3 {
        self.layers
            .iter()
            .fold(self.let_through(), |k, l| k * l.let_through())
    }

    /// What light from behind comes through, per channel: `filter · colour
    /// + transmit`.
    pub fn let_through(&self) -> DVec3 {
        self.color * self.filter + DVec3::splat(self.transmit)
    }

    /// The colour of a highlight for a light of colour `light`: the
    /// light's, tinted towards the surface's colour by `metallic` (POV-Ray's
    /// empirical Fresnel falloff in the angle between normal and light,
    /// whose cosine is `cos`).
    pub fn highlight(&self, light: DVec3, cos: f64) -> DVec3 {
        if self.metallic <= 0.0 {
            return light;
        }
        light * metallic_tint(self.metallic, self.color, cos)
    }

    /// glTF's metallic and roughness for this finish: the mirror
    /// reflectance stands for metalness, and the Phong exponent maps to
    /// roughness by the usual Blinn-Phong to GGX match (α² = 2/(n + 2),
    /// roughness = √α); no specular at all is fully rough.
    pub fn metallic_roughness(&self) -> (f32, f32) {
        // A Phong lobe of exponent n is about a Blinn one of 4n.
        let exponent = if self.specular > 0.0 {
            Some(self.shininess)
        } else if self.phong > 0.0 {
            Some(4.0 * self.phong_size)
        } else {
            None
        };
        let roughness = exponent.map_or(1.0, |n| (2.0 / (n + 2.0)).sqrt().sqrt());
        (
            self.reflection.clamp(0.0, 1.0) as f32,
            roughness.clamp(0.0, 1.0) as f32,
        )
    }

    /// Whether the material holds patterns (a pigment, a normal or a
    /// texture map), which move with the object.
    pub fn has_patterns(&self) -> bool {
        self.pigment.is_some()
            || self.normal.is_some()
            || self.texture_map.is_some()
            || self.layers.iter().any(Material::has_patterns)
    }

    /// Moves the material's patterns by `inv` (the inverse of a transform
    /// applied after them).
    pub fn move_patterns(&mut self, inv: &glam::DAffine3) {
        if let Some(p) = &mut self.pigment {
            p.move_by(inv);
        }
        if let Some(b) = &mut self.normal {
            b.place.to_pattern *= *inv;
        }
        if let Some(t) = &mut self.texture_map {
            t.move_by(inv);
        }
        self.layers.iter_mut().for_each(|l| l.move_patterns(inv));
    }

    /// This material at world point `p` of a surface whose outward normal
    /// there is `n`: its texture map's pick there, its pigment's colour
    /// there, and no pigment (the normal pattern stays, to tilt the
    /// normal there).
    pub fn at(&self, p: DVec3, n: DVec3) -> Material {
        if let Some(t) = &self.texture_map {
            let mut m = t.at(p, n);
            m.no_shadow |= self.no_shadow;
            m.layers.extend(self.layers.iter().map(|l| l.at(p, n)));
            return m;
        }
        let (color, filter, transmit) = match &self.pigment {
            Some(g) => {
                let c = g.rgbft_on(p, n);
                (c.colour, c.filter, c.transmit)
            }
            None => (self.color, self.filter, self.transmit),
        };
        Material {
            normal: self.normal.clone(),
            color,
            filter,
            transmit,
            ior: self.ior,
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            shininess: self.shininess,
            reflection: self.reflection,
            pigment: None,
            phong: self.phong,
            phong_size: self.phong_size,
            brilliance: self.brilliance,
            metallic: self.metallic,
            reflection_rule: self.reflection_rule,
            texture_map: None,
            no_shadow: self.no_shadow,
            variable_reflection: self.variable_reflection,
            conserve_energy: self.conserve_energy,
            fade: self.fade,
            layers: if self.layers.is_empty() {
                Vec::new()
            } else {
                self.layers.iter().map(|l| l.at(p, n)).collect()
            },
        }
    }

    /// The weighted mix of materials at `p`, on a surface of outward
    /// normal `n` (weights need not sum to one).
    pub fn mix_at(parts: &[(f64, &Material)], p: DVec3, n: DVec3) -> Material {
        if parts
            .iter()
            .all(|(_, m)| m.pigment.is_none() && m.texture_map.is_none() && m.layers.is_empty())
        {
            return Material::mix(parts);
        }
        let at: Vec<(f64, Material)> = parts.iter().map(|(w, m)| (*w, m.at(p, n))).collect();
        let refs: Vec<(f64, &Material)> = at.iter().map(|(w, m)| (*w, m)).collect();
        Material::mix(&refs)
    }

    /// The weighted mix of materials (weights need not sum to one); the
    /// normal pattern is the heaviest part's.
    pub fn mix(parts: &[(f64, &Material)]) -> Material {
        let total: f64 = parts.iter().map(|p| p.0).sum();
        if total <= 0.0 {
            return parts.first().map(|p| p.1.clone()).unwrap_or_default();
        }
        let heaviest = parts.iter().max_by(|a, b| a.0.total_cmp(&b.0)).map(|p| p.1);
        let mut m = Material {
            color: DVec3::ZERO,
            ambient: 0.0,
            diffuse: 0.0,
            specular: 0.0,
            shininess: 0.0,
            reflection: 0.0,
            pigment: None,
            normal: heaviest.and_then(|m| m.normal.clone()),
            phong: 0.0,
            phong_size: 0.0,
            brilliance: 0.0,
            metallic: 0.0,
            reflection_rule: heaviest.map_or(ReflectionRule::Blend, |m| m.reflection_rule),
            filter: 0.0,
            transmit: 0.0,
            ior: heaviest.map_or(1.0, |m| m.ior),
            texture_map: None,
            no_shadow: heaviest.is_some_and(|m| m.no_shadow),
            layers: heaviest.map_or(Vec::new(), |m| m.layers.clone()),
            variable_reflection: heaviest.and_then(|m| m.variable_reflection),
            conserve_energy: heaviest.is_some_and(|m| m.conserve_energy),
            fade: heaviest.and_then(|m| m.fade),
        };
        for (w, p) in parts {
            let w = w / total;
            m.color += p.color * w;
            m.ambient += p.ambient * w;
            m.diffuse += p.diffuse * w;
            m.specular += p.specular * w;
            m.shininess += p.shininess * w;
            m.reflection += p.reflection * w;
            m.phong += p.phong * w;
            m.phong_size += p.phong_size * w;
            m.brilliance += p.brilliance * w;
            m.metallic += p.metallic * w;
            m.filter += p.filter * w;
            m.transmit += p.transmit * w;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spotlights_are_full_inside_and_fade_to_nothing() {
        let spot = Light::Spot {
            position: DVec3::ZERO,
            point_at: DVec3::NEG_Y,
            radius: 20.0,
            falloff: 40.0,
            tightness: 0.0,
            color: DVec3::ONE,
            shadowless: false,
        };
        let at = |deg: f64| {
            let a = deg.to_radians();
            spot.spot_factor(DVec3::new(a.sin(), -a.cos(), 0.0))
        };
        assert_eq!(at(0.0), 1.0);
        assert_eq!(at(19.0), 1.0);
        assert_eq!(at(41.0), 0.0);
        let mid = at(30.0);
        assert!(mid > 0.0 && mid < 1.0 && at(25.0) > mid && at(35.0) < mid);
        let point = Light::Point {
            position: DVec3::ZERO,
            color: DVec3::ONE,
            shadowless: false,
        };
        assert_eq!(point.spot_factor(DVec3::X), 1.0);
    }
}
