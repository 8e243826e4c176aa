//! Shading a ray: the surface it meets, lit by each light through what
//! blocks or filters the way, with what it lets through and what it
//! mirrors; a missing ray sees the sky.

use crate::material::{Light, Material, ReflectionRule};
use crate::render::Shading;
use crate::tracer::Tracer;
use blobtree_field::{Hit, Ray};
use glam::DVec3;

/// A pixel's shaded colour, its coverage, and its centre ray's depth and
/// normal.
pub(crate) struct Pixel {
    pub(crate) color: DVec3,
    pub(crate) alpha: f64,
    pub(crate) depth: f64,
    pub(crate) normal: DVec3,
}

/// What shading a frame reads, set up once per frame.
pub(crate) struct Shader<'a> {
    tracer: &'a Tracer,
    shading: &'a Shading,
    max_depth: u32,
    camera: crate::camera::CameraBasis,
    eps: f64,
    /// The one material every primitive uses, when that is so.
    uniform: Option<Material>,
    /// Whether some material lets light through: rays then go on through
    /// surfaces and shadows are filtered (otherwise the opaque paths).
    transparent: bool,
    /// Whether some material casts no shadow (shadow rays then walk
    /// their crossings).
    shadowless: bool,
}

impl<'a> Shader<'a> {
    pub(crate) fn new(tracer: &'a Tracer, shading: &'a Shading, max_depth: u32) -> Self {
        let mut names = std::collections::BTreeSet::new();
        tracer.for_each_material(&mut |m| {
            names.insert(m.map(str::to_string));
        });
        let uniform = match names.len() {
            0 => Some(shading.default_material.clone()),
            1 => Some(
                shading
                    .material(names.iter().next().expect("one").as_deref())
                    .clone(),
            ),
            _ => None,
        };
        let transparent = shading.default_material.may_let_through()
            || shading.materials.values().any(Material::may_let_through);
        let shadowless =
            shading.default_material.no_shadow || shading.materials.values().any(|m| m.no_shadow);
        Shader {
            tracer,
            shading,
            max_depth,
            camera: shading.camera.basis(),
            eps: 1e-6 * tracer.size(),
            uniform,
            transparent,
            shadowless,
        }
    }

    pub(crate) fn pixel(&self, x: u32, y: u32, w: u32, h: u32, samples: u32) -> Pixel {
        let cam = &self.camera;
        let centre = cam.ray(f64::from(x) + 0.5, f64::from(y) + 0.5, w, h);
        let (c0, clear0, hit) = self.trace(&centre, 0, 1.0, true);
        let mut color = c0;
        let mut clear = clear0;
        for i in 1..samples {
            // R2 low-discrepancy offsets: deterministic and well spread.
            let fx = (0.5 + f64::from(i) * 0.754_877_666_246_692_7).fract();
            let fy = (0.5 + f64::from(i) * 0.569_840_290_998_053_2).fract();
            let r = cam.ray(f64::from(x) + fx, f64::from(y) + fy, w, h);
            let (c, k, _) = self.trace(&r, 0, 1.0, true);
            color += c;
            clear += k;
        }
        color /= f64::from(samples);
        let g = self.shading.working_gamma;
        if g != 1.0 {
            color = color.clamp(DVec3::ZERO, DVec3::ONE).powf(g);
        }
        let (depth, normal) = hit.map_or((f64::INFINITY, DVec3::ZERO), |h| (h.t, h.normal));
        Pixel {
            color,
            alpha: 1.0 - clear / f64::from(samples),
            depth,
            normal,
        }
    }

    fn material_at(&self, p: DVec3, n: DVec3) -> Material {
        if let Some(m) = &self.uniform {
            return m.at(p, n);
        }
        self.shading.material_at(self.tracer.field(), p, n)
    }

    /// The colour `ray` sees, `in_air` where it travels outside objects
    /// (where the scene's fog is), how clear its way to the background is
    /// (see [`Shader::surface`]), and what it meets.
    fn trace(&self, ray: &Ray, depth: u32, weight: f64, in_air: bool) -> (DVec3, f64, Option<Hit>) {
        let (c, clear, hit) = self.surface(ray, depth, weight, in_air);
        if !in_air || self.shading.fog.is_empty() {
            return (c, clear, hit);
        }
        let len = ray.dir.length();
        let width = hit.map_or(crate::fog::FAR, |h| h.t * len);
        let (c, kept) = crate::fog::through(&self.shading.fog, ray.origin, ray.dir / len, width, c);
        // Fog hides the background as much as it hides the colour.
        (c, clear * kept.element_sum() / 3.0, hit)
    }

    /// The colour of what `ray` meets (the sky where it meets nothing),
    /// and how much of the background it sees straight through what it
    /// meets: 1 on a miss, the share let through times what lies behind
    /// at a surface, 0 past the depth limit. What mirrors show does not
    /// count: this is POV-Ray's +UA alpha, where a mirror is opaque.
    /// `weight` is the share of the pixel this ray's colour makes.
    fn surface(
        &self,
        ray: &Ray,
        depth: u32,
        weight: f64,
        in_air: bool,
    ) -> (DVec3, f64, Option<Hit>) {
        let hit = if self.transparent {
            self.tracer.next_crossing(ray, 0.0, f64::INFINITY)
        } else {
            self.tracer.first_hit(ray, 0.0, f64::INFINITY)
        };
        let Some(hit) = hit else {
            return (self.shading.sky_colour(ray.dir), 1.0, None);
        };
        let p = ray.at(hit.t);
        let m = self.material_at(p, hit.normal);
        // The normal turns to face the eye, then bumps tilt it (POV-Ray's
        // order: a surface seen from inside is tilted as seen); each layer
        // has its own.
        let raw = if hit.normal.dot(ray.dir) > 0.0 {
            -hit.normal
        } else {
            hit.normal
        };
        let facing = |layer: &Material| match &layer.normal {
            Some(b) => b.perturb(p, raw),
            None => raw,
        };
        let n = facing(&m);
        let start = p + n * self.eps;
        let d = ray.dir.normalize();
        // The relative index the ray meets, for Fresnel's law.
        let ior = if d.dot(hit.normal) < 0.0 {
            m.ior
        } else {
            1.0 / m.ior
        };
        // A variable mirror's reflectivity per channel (`None`: constant).
        let variable = |layer: &Material, n: DVec3| {
            layer
                .variable_reflection
                .map(|v| v.at(layer.reflection, layer.color, -d.dot(n), ior))
        };
        // conserve_energy: what a layer mirrors is not let through.
        let conserve = |layer: &Material, n: DVec3, through: &mut DVec3| {
            if layer.conserve_energy {
                let k = variable(layer, n).unwrap_or(DVec3::splat(layer.reflection));
                *through *= (DVec3::ONE - k).min(DVec3::ONE);
            }
        };
        let mut through = m.let_through();
        conserve(&m, n, &mut through);
        let mut c;
        let mut mirrors = Vec::new();
        if m.layers.is_empty() {
            c = self.lit(&m, n, ray, start, &mut []);
        } else {
            // Layered: each layer below shows through what those above let
            // through (POV-Ray stops where that is under its 1/255
            // bailout); the lights' shadows are the same for all.
            let mut shadows = vec![None; self.shading.lights.len()];
            c = self.lit(&m, n, ray, start, &mut shadows);
            for layer in &m.layers {
                if grey(through).abs() < 1.0 / 255.0 {
                    break;
                }
                let ln = facing(layer);
                c += self.lit(layer, ln, ray, start, &mut shadows) * through;
                if layer.mirrors() {
                    mirrors.push((layer, ln));
                }
                through *= layer.let_through();
                conserve(layer, ln, &mut through);
            }
        }
        let mut clear = 0.0;
        let adc = self.shading.adc_bailout;
        let through_weight = weight * through.max_element();
        if through != DVec3::ZERO && depth < self.max_depth && through_weight >= adc {
            // On through the surface, bent by the interior's index.
            let dir = refract(d, hit.normal, m.ior);
            let through_ray = Ray {
                origin: p + dir * self.eps,
                dir,
            };
            // Leaving an object, the ray is in the air again; what it
            // brings from behind faded on its way inside.
            let leaving = d.dot(hit.normal) > 0.0;
            let (behind, clear_behind, _) =
                self.trace(&through_ray, depth + 1, through_weight, leaving);
            let kept = match m.fade.filter(|_| leaving) {
                Some(f) => {
                    let k = f.kept(hit.t * ray.dir.length());
                    c += behind * through * k;
                    through * k
                }
                None => {
                    c += behind * through;
                    through
                }
            };
            // A share, whatever a transmit past 1 lets through.
            clear = (clear_behind * kept.element_sum() / 3.0).clamp(0.0, 1.0);
        }
        // Each layer's mirror adds at its own strength, as POV-Ray adds
        // them.
        for (layer, n) in std::iter::once((&m, n)).chain(mirrors) {
            if !layer.mirrors() || depth >= self.max_depth {
                continue;
            }
            let r = Ray {
                origin: start,
                dir: d - 2.0 * d.dot(n) * n,
            };
            let var = variable(layer, n);
            let k = var.unwrap_or(DVec3::splat(layer.reflection));
            let mirror_weight = weight * k.max_element();
            let rc = if mirror_weight >= adc {
                self.trace(&r, depth + 1, mirror_weight, in_air).0
            } else {
                DVec3::ZERO
            };
            c = match (var, layer.reflection_rule) {
                (None, ReflectionRule::Blend) => {
                    c * (1.0 - layer.reflection) + rc * layer.reflection
                }
                (None, ReflectionRule::Add) => c + rc * layer.reflection,
                (Some(k), rule) => {
                    let e = layer.variable_reflection.map_or(1.0, |v| v.exponent);
                    let rc = if e == 1.0 {
                        rc
                    } else {
                        rc.max(DVec3::ZERO).powf(e)
                    };
                    match rule {
                        ReflectionRule::Blend => c * (DVec3::ONE - k) + rc * k,
                        ReflectionRule::Add => c + rc * k,
                    }
                }
            };
        }
        (c, clear, Some(hit))
    }

    /// One layer's own light at a surface point of eye-facing normal `n`:
    /// its ambient, and each light's diffuse light and highlights, through
    /// what blocks or filters the way from `start`. What the layer lets
    /// through takes its share of the ambient and diffuse light (POV-Ray's
    /// rule, past 1 too; highlights stay). `shadows` (empty, or one per light) keeps
    /// each light's shadow for the next layer at the same point.
    #[inline(always)]
    fn lit(
        &self,
        m: &Material,
        n: DVec3,
        ray: &Ray,
        start: DVec3,
        shadows: &mut [Option<Option<DVec3>>],
    ) -> DVec3 {
        let clear = m.filter + m.transmit;
        // Not clamped: POV-Ray lets a transmit above 1 take away more
        // than the surface's own light (a lens of transmit 100 and
        // ambient 0.5 before the camera stretches the contrast).
        let opacity = (1.0 - clear).min(1.0);
        let mut c = m.color * m.ambient;
        if clear > 0.0 {
            c *= opacity;
        }
        for (i, light) in self.shading.lights.iter().enumerate() {
            let (l, dist, lc) = match light {
                Light::Point {
                    position, color, ..
                } => {
                    let v = *position - start;
                    (v.normalize(), v.length(), *color)
                }
                Light::Spot {
                    position, color, ..
                } => {
                    let v = *position - start;
                    let k = light.spot_factor(-v.normalize());
                    if k <= 0.0 {
                        continue;
                    }
                    (v.normalize(), v.length(), *color * k)
                }
                Light::Directional {
                    direction, color, ..
                } => (-direction.normalize(), f64::INFINITY, *color),
            };
            let ndl = n.dot(l);
            if ndl <= 0.0 {
                continue;
            }
            let lc = match shadows.get_mut(i) {
                _ if light.shadowless() => Some(lc),
                None => self.light_through(start, l, dist, lc),
                Some(Some(k)) => *k,
                Some(slot) => *slot.insert(self.light_through(start, l, dist, lc)),
            };
            let Some(lc) = lc else {
                continue;
            };
            let lambert = if m.brilliance == 1.0 {
                ndl
            } else {
                ndl.powf(m.brilliance)
            };
            let mut add = m.color * (m.diffuse * lambert);
            if clear > 0.0 {
                add *= opacity;
            }
            // The highlights' strength: Blinn's specular, POV-Ray's Phong.
            let mut shine = 0.0;
            if m.specular > 0.0 {
                let hv = (l - ray.dir.normalize()).normalize();
                shine += m.specular * n.dot(hv).max(0.0).powf(m.shininess);
            }
            if m.phong > 0.0 {
                // The view direction mirrored about the normal.
                let d = ray.dir.normalize();
                let cos = (d - 2.0 * d.dot(n) * n).dot(l);
                if cos > 0.0 {
                    shine += m.phong * cos.powf(m.phong_size);
                }
            }
            if m.metallic > 0.0 {
                c += add * lc + m.highlight(lc, ndl) * shine;
            } else {
                add += DVec3::splat(shine);
                c += add * lc;
            }
        }
        c
    }

    /// A light of colour `lc` at `dist` along unit `l` from `start`, as it
    /// arrives there: `None` where blocked.
    #[inline(always)]
    fn light_through(&self, start: DVec3, l: DVec3, dist: f64, lc: DVec3) -> Option<DVec3> {
        let shadow = Ray {
            origin: start,
            dir: l,
        };
        if self.transparent || self.shadowless {
            let k = self.shadow_through(&shadow, dist);
            (k != DVec3::ZERO).then(|| lc * k)
        } else if self.tracer.blocked(&shadow, 0.0, dist) {
            None
        } else {
            Some(lc)
        }
    }
}

/// POV-Ray's grey of a colour (its luminance weights).
fn grey(c: DVec3) -> f64 {
    c.dot(DVec3::new(0.297, 0.589, 0.114))
}

/// Most transparent surfaces a shadow ray is followed through.
const MAX_SHADOW_CROSSINGS: usize = 64;

impl Shader<'_> {
    /// How much of a light `dist` along `ray` arrives: 1 unblocked, 0 by an
    /// opaque surface, and through transparent ones what each lets
    /// through (unbent, as POV-Ray's shadows); surfaces that cast no
    /// shadow are passed.
    fn shadow_through(&self, ray: &Ray, dist: f64) -> DVec3 {
        let mut k = DVec3::ONE;
        let mut origin = ray.origin;
        let mut left = dist;
        for _ in 0..MAX_SHADOW_CROSSINGS {
            let r = Ray {
                origin,
                dir: ray.dir,
            };
            let Some(h) = self.tracer.next_crossing(&r, 0.0, left) else {
                return k;
            };
            let q = r.at(h.t);
            let m = self.material_at(q, h.normal);
            if m.no_shadow {
                // Passed as if it were not there.
            } else if m.layers.is_empty() && m.filter + m.transmit <= 0.0 {
                return DVec3::ZERO;
            } else {
                k *= m.let_through_layers();
                // Leaving the inside, the light faded on its way there.
                if let Some(f) = m.fade.filter(|_| h.normal.dot(ray.dir) > 0.0) {
                    k *= f.kept(h.t * ray.dir.length());
                }
            }
            if k.max_element() < 1e-4 {
                return DVec3::ZERO;
            }
            origin = q + ray.dir * self.eps;
            left -= h.t + self.eps;
            if left <= 0.0 {
                return k;
            }
        }
        DVec3::ZERO
    }
}

/// `d` (unit) through a surface of outward unit normal `n` into or out of
/// a medium of index `ior` by Snell's law; past the critical angle, `d`
/// mirrored (total internal reflection). `ior` 1 leaves `d` as it is.
fn refract(d: DVec3, n: DVec3, ior: f64) -> DVec3 {
    if ior == 1.0 || n == DVec3::ZERO {
        return d;
    }
    let (eta, nn) = if d.dot(n) < 0.0 {
        (1.0 / ior, n)
    } else {
        (ior, -n)
    };
    let cos_i = -d.dot(nn);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        d + 2.0 * cos_i * nn
    } else {
        (eta * d + (eta * cos_i - k.sqrt()) * nn).normalize()
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    /// Snell's law into and out of glass, the critical angle's total
    /// internal reflection, and index 1 passing straight through.
    #[test]
    fn refraction_bends_by_snell_and_reflects_past_the_critical_angle() {
        let n = DVec3::Y;
        let a = 30f64.to_radians();
        let d = DVec3::new(a.sin(), -a.cos(), 0.0);
        let inside = super::refract(d, n, 1.5);
        assert!((inside.x - a.sin() / 1.5).abs() < 1e-12 && inside.y < 0.0);
        // Out again through a parallel face (its outward normal −y): the
        // same direction as before.
        let out = super::refract(inside, -n, 1.5);
        assert!((out - d).length() < 1e-12, "{out}");
        // From inside at 60 degrees (past asin(1/1.5) = 41.8): mirrored.
        let b = 60f64.to_radians();
        let up = DVec3::new(b.sin(), b.cos(), 0.0);
        assert_eq!(
            super::refract(up, n, 1.5),
            DVec3::new(b.sin(), -b.cos(), 0.0)
        );
        assert_eq!(super::refract(d, n, 1.0), d);
    }
}
