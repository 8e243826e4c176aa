//! `fog { }`: POV-Ray's constant (`fog_type 1`) and ground (`fog_type 2`)
//! fogs, with their turbulence, read into [`blobtree_trace::Fog`].

use super::cursor::{Cursor, Result};
use super::pattern::turbulence_item;
use super::texture::{rgbft, starts_colour};
use super::transform::{is_transform, transform};
use blobtree_field::noise::Generator;
use blobtree_trace::{Fog, FogTurbulence, GroundFog, TurbulenceWarp};
use glam::DVec3;

/// A fog's body after `fog`, with the scene's noise generator.
pub(crate) fn fog_body(c: &mut Cursor, generator: Generator) -> Result<Fog> {
    c.punct('{')?;
    let open = c.pos();
    let mut ground = false;
    let (mut distance, mut rgb) = (0.0, [0.0; 5]);
    let (mut offset, mut alt, mut up) = (0.0, 1.0, DVec3::Y);
    let mut turb: Option<TurbulenceWarp> = None;
    let mut depth = 0.5;
    while !c.eat_punct('}') {
        let pos = c.pos();
        if starts_colour(c) {
            rgb = rgbft(c)?;
            continue;
        }
        let Some(w) = c.word() else {
            return c.expected("a fog item or `}`");
        };
        match w.as_str() {
            "fog_type" => {
                c.next();
                let t = c.float()?;
                if t != 1.0 && t != 2.0 {
                    return c.err(pos, format!("expected fog_type 1 or 2, got {t}"));
                }
                ground = t == 2.0;
            }
            "distance" => {
                c.next();
                distance = c.float()?;
            }
            "fog_offset" => {
                c.next();
                offset = c.float()?;
            }
            "fog_alt" => {
                c.next();
                alt = c.float()?;
            }
            "up" => {
                c.next();
                up = c.vector()?;
            }
            "turb_depth" => {
                c.next();
                depth = c.float()?;
            }
            "turbulence" | "octaves" | "omega" | "lambda" => {
                c.next();
                turbulence_item(c, &w, turb.get_or_insert_with(TurbulenceWarp::default))?;
            }
            w if is_transform(w) => {
                // A fog's transforms turn its up direction.
                up = transform(c)?.transform_vector3(up);
            }
            w => {
                let w = w.to_string();
                return c.err(pos, format!("expected a fog item or `}}`, found `{w}`"));
            }
        }
    }
    // POV-Ray ignores a fog of no distance; a negative one is an error.
    if !(distance.is_finite() && distance >= 0.0) {
        return c.err(
            open,
            format!("a fog's distance must be >= 0, got {distance}"),
        );
    }
    if ground && !(alt.is_finite() && alt > 0.0 && up.length() > 0.0 && up.is_finite()) {
        return c.err(
            open,
            format!("a ground fog needs fog_alt > 0 and a non-zero up, got {alt} and {up}"),
        );
    }
    Ok(Fog {
        distance,
        color: DVec3::new(rgb[0], rgb[1], rgb[2]),
        filter: rgb[3],
        transmit: rgb[4],
        ground: ground.then(|| GroundFog {
            offset,
            alt,
            up: up.normalize(),
        }),
        turbulence: turb.map(|t| FogTurbulence {
            scale: t.amount,
            depth,
            sum: t.sum,
            generator,
        }),
    })
}
