//! Frame ranges: `--frames 0..=119`, `--subset 40..=59`, output names with
//! `####` for the zero-padded frame number (as in Blender), and the scene
//! at each frame (a keyed scene's snapshot, or a .pov file read again with
//! POV-Ray's clock).

use anyhow::{bail, Context};
use blobtree_scene::{PovClock, Scene};
use std::path::{Path, PathBuf};

/// The frame options `render` and `mesh` share.
#[derive(clap::Args, Debug)]
pub(crate) struct FrameArgs {
    /// Frames FIRST..=LAST (or FIRST..END, or one frame); alone, the
    /// scene's whole range. The output name takes the frame number where
    /// its `#`s are: `-o out/frame_####.png`.
    #[arg(long, value_parser = parse_frames, num_args = 0..=1, default_missing_value = "all")]
    pub frames: Option<FrameSpec>,
    /// Only these frames of the range; the clock still runs over the whole
    /// range, as POV-Ray's +SF/+EF.
    #[arg(long, value_parser = parse_frames, requires = "frames")]
    pub subset: Option<FrameSpec>,
    /// Leave frames whose output file exists alone.
    #[arg(long, requires = "frames")]
    pub skip_existing: bool,
    /// POV-Ray's clock over the range, as INITIAL,FINAL (+KI, +KF).
    #[arg(long, value_parser = parse_clock, default_value = "0,1", allow_hyphen_values = true)]
    pub clock: (f64, f64),
}

/// The largest frame number (POV-Ray's clock takes them as signed).
const MAX_FRAME_NUMBER: u64 = 1 << 40;

/// An inclusive range of frame numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Frames {
    pub first: u64,
    pub last: u64,
}

impl Frames {
    pub fn len(&self) -> u64 {
        self.last - self.first + 1
    }

    pub fn iter(&self) -> impl Iterator<Item = u64> {
        self.first..=self.last
    }
}

/// Frames as given on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FrameSpec {
    /// The scene's own range.
    All,
    /// These frames.
    Range(Frames),
}

impl FrameSpec {
    /// These frames, or `own` for all.
    pub fn or(self, own: Frames) -> Frames {
        match self {
            FrameSpec::All => own,
            FrameSpec::Range(f) => f,
        }
    }
}

/// `A..=B`, `A..B` (B excluded) or `A`; `all` is the scene's own range.
pub(crate) fn parse_frames(s: &str) -> Result<FrameSpec, String> {
    let s = s.trim();
    if s == "all" {
        return Ok(FrameSpec::All);
    }
    let num = |v: &str| {
        v.trim()
            .parse::<u64>()
            .map_err(|_| format!("expected frames as A..=B, A..B or A, got `{s}`"))
    };
    let (first, last) = if let Some((a, b)) = s.split_once("..=") {
        (num(a)?, num(b)?)
    } else if let Some((a, b)) = s.split_once("..") {
        let b = num(b)?;
        if b == 0 {
            return Err(format!("`{s}` holds no frames"));
        }
        (num(a)?, b - 1)
    } else {
        let a = num(s)?;
        (a, a)
    };
    if last < first {
        return Err(format!(
            "`{s}` holds no frames: the last comes before the first"
        ));
    }
    if last > MAX_FRAME_NUMBER {
        return Err(format!("`{s}`: frame numbers go up to {MAX_FRAME_NUMBER}"));
    }
    if last - first >= blobtree_scene::MAX_FRAMES {
        return Err(format!(
            "`{s}`: at most {} frames",
            blobtree_scene::MAX_FRAMES
        ));
    }
    Ok(FrameSpec::Range(Frames { first, last }))
}

/// An output name; a run of `#` takes the frame number, zero-padded to its
/// length (the last run, when there are several).
#[derive(Clone, Debug)]
pub(crate) struct Pattern {
    path: PathBuf,
    /// Byte range of the `#` run in the file name.
    run: Option<(usize, usize)>,
}

impl Pattern {
    pub fn new(path: &Path) -> Pattern {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
        let run = name.as_deref().and_then(|n| {
            let end = n.rfind('#')? + 1;
            let start = n[..end].trim_end_matches('#').len();
            Some((start, end))
        });
        Pattern {
            path: path.to_path_buf(),
            run,
        }
    }

    pub fn has_number(&self) -> bool {
        self.run.is_some()
    }

    /// The file for the first of `frames`, its folder created (farms write
    /// into folders that do not exist yet); `None` for no frames.
    pub fn first_in_place(&self, frames: &[u64]) -> anyhow::Result<Option<PathBuf>> {
        let Some(&f) = frames.first() else {
            return Ok(None);
        };
        let p = self.path(f);
        if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
        }
        Ok(Some(p))
    }

    /// The file for `frame`.
    pub fn path(&self, frame: u64) -> PathBuf {
        let Some((a, b)) = self.run else {
            return self.path.clone();
        };
        let name = self
            .path
            .file_name()
            .expect("a file name")
            .to_string_lossy();
        let file = format!("{}{frame:0width$}{}", &name[..a], &name[b..], width = b - a);
        self.path.with_file_name(file)
    }
}

/// Where frames come from.
pub(crate) enum Source {
    /// A RON/JSON or built-in scene: its keys give each frame.
    Scene(Box<Scene>),
    /// A POV-Ray file, read again for each frame with its clock.
    Pov { text: String, file: String },
}

impl Source {
    pub fn load(path: Option<&Path>) -> anyhow::Result<(String, Source)> {
        if let Some(p) = path.filter(|p| crate::pov::is_pov(p)) {
            let file = p.display().to_string();
            let text = crate::pov::read(p)?;
            // Reading it once here gives its errors and messages before
            // any frame.
            crate::pov::parse(&text, &file, &PovClock::default(), true)?;
            return Ok((file.clone(), Source::Pov { text, file }));
        }
        let (name, scene) = crate::load_scene(path)?;
        Ok((name, Source::Scene(Box::new(scene))))
    }

    /// The scene's own range: its frame count, or one frame for a .pov
    /// file (POV-Ray's default +KFI1 +KFF1).
    pub fn own_range(&self) -> Frames {
        match self {
            Source::Scene(s) => Frames {
                first: 0,
                last: s.frame_count() - 1,
            },
            Source::Pov { .. } => Frames { first: 1, last: 1 },
        }
    }

    /// The still scene at `frame` of `range` (the whole range, which sets
    /// POV-Ray's clock even when a subset is rendered).
    pub fn at(&self, frame: u64, range: Frames, clock: (f64, f64)) -> anyhow::Result<Scene> {
        match self {
            Source::Scene(s) => {
                let t = s.time_of(frame);
                s.at(t).map_err(|e| anyhow::anyhow!("frame {frame}: {e}"))
            }
            Source::Pov { text, file } => {
                let c =
                    PovClock::frame(frame as i64, (range.first as i64, range.last as i64), clock);
                crate::pov::parse(text, file, &c, false)
                    .with_context(|| format!("frame {frame} (clock {})", c.clock))
            }
        }
    }
}

/// The frames to make: `subset` (default: all of `range`), which must lie
/// inside `range`.
pub(crate) fn chosen(range: Frames, subset: Option<FrameSpec>) -> anyhow::Result<Frames> {
    let s = subset.unwrap_or(FrameSpec::All).or(range);
    if s.first < range.first || s.last > range.last {
        bail!(
            "--subset {}..={} is not inside the frame range {}..={}",
            s.first,
            s.last,
            range.first,
            range.last
        );
    }
    Ok(s)
}

/// `--clock A,B`: POV-Ray's +KI and +KF.
pub(crate) fn parse_clock(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected INITIAL,FINAL, got `{s}`"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("expected two finite numbers INITIAL,FINAL, got `{s}`"))
    };
    Ok((p(a)?, p(b)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_patterns() {
        let f = |s| match parse_frames(s).unwrap() {
            FrameSpec::Range(f) => f,
            FrameSpec::All => panic!("all"),
        };
        assert_eq!(
            f("0..=119"),
            Frames {
                first: 0,
                last: 119
            }
        );
        assert_eq!(
            f("0..120"),
            Frames {
                first: 0,
                last: 119
            }
        );
        assert_eq!(
            f("37"),
            Frames {
                first: 37,
                last: 37
            }
        );
        assert_eq!(parse_frames("all").unwrap(), FrameSpec::All);
        assert!(parse_frames("5..=2").is_err());
        assert!(parse_frames("a..b").is_err());
        assert!(parse_frames("3..0").is_err());
        assert!(parse_frames("18446744073709551615").is_err());
        let p = Pattern::new(Path::new("out/frame_####.png"));
        assert_eq!(p.path(7), Path::new("out/frame_0007.png"));
        assert_eq!(p.path(123456), Path::new("out/frame_123456.png"));
        let p = Pattern::new(Path::new("out/a#b_##.glb"));
        assert_eq!(p.path(3), Path::new("out/a#b_03.glb"));
        assert!(!Pattern::new(Path::new("anim.glb")).has_number());
        let r = |first, last| FrameSpec::Range(Frames { first, last });
        assert!(chosen(Frames { first: 0, last: 9 }, Some(r(5, 12))).is_err());
        assert_eq!(
            chosen(Frames { first: 0, last: 9 }, Some(r(2, 3))).unwrap(),
            Frames { first: 2, last: 3 }
        );
    }
}
