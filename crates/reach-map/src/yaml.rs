//! The map's YAML: map_server's flat `key: value` form, read strictly by hand (every key
//! known, none twice, every value of its type), so that no YAML library is needed.

use crate::MapError;

/// How pixel values become occupancy values (map_server's `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// Occupied (100), free (0) or unknown (-1): the default.
    #[default]
    Trinary,
    /// Occupied and free as in trinary; in between, the occupancy scaled to 0..100;
    /// a pixel that is not opaque is unknown.
    Scale,
    /// The pixel value itself when it is 0..=100, else unknown.
    Raw,
}

/// A map's YAML as map_server reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct MapYaml {
    /// The image's path as written (relative paths are relative to the YAML's folder).
    pub image: String,
    /// Metres per pixel.
    pub resolution: f64,
    /// The lower-left pixel's pose in the map frame: x (m), y (m), yaw (rad).
    pub origin: [f64; 3],
    /// Whether white is occupied and black free (rather than the reverse).
    pub negate: bool,
    /// Occupancy above which a pixel is occupied.
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free.
    pub free_thresh: f64,
    /// How pixel values become occupancy values.
    pub mode: Mode,
}

/// The keys map_server reads; `mode` alone may be left out.
const KEYS: [&str; 7] = [
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
];

fn err(line: usize, message: String) -> MapError {
    MapError::Yaml(format!("line {line}: {message}"))
}

/// The text of `line` before a comment (`#` at the start or after a blank, outside quotes).
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    let mut prev_blank = true;
    for (i, ch) in line.char_indices() {
        match quote {
            Some(q) if ch == q => quote = None,
            Some(_) => {}
            None if ch == '"' || ch == '\'' => quote = Some(ch),
            None if ch == '#' && prev_blank => return &line[..i],
            None => {}
        }
        prev_blank = ch == ' ' || ch == '\t';
    }
    line
}

/// A scalar without its quotes, if it has matching ones.
fn unquote(v: &str) -> &str {
    for q in ['"', '\''] {
        if v.len() >= 2 && v.starts_with(q) && v.ends_with(q) {
            return &v[1..v.len() - 1];
        }
    }
    v
}

fn number(line: usize, key: &str, v: &str) -> Result<f64, MapError> {
    match unquote(v).parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(err(line, format!("`{key}` is {v:?}, not a number"))),
    }
}

impl MapYaml {
    /// Parses a map's YAML and checks its values: `resolution` above 0, the thresholds
    /// within 0..=1 with `free_thresh` below `occupied_thresh`.
    pub fn parse(text: &str) -> Result<Self, MapError> {
        let mut found: [Option<(usize, &str)>; 7] = [None; 7];
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let body = strip_comment(raw).trim_end();
            if body.trim().is_empty() || (line == 1 && body == "---") {
                continue;
            }
            if body.starts_with([' ', '\t']) {
                return Err(err(
                    line,
                    "indented: a map's YAML is a flat list of `key: value` lines".into(),
                ));
            }
            let Some((key, value)) = body.split_once(':') else {
                return Err(err(line, format!("{body:?} is not a `key: value` line")));
            };
            let (key, value) = (key.trim(), value.trim());
            let Some(k) = KEYS.iter().position(|&k| k == key) else {
                return Err(err(
                    line,
                    format!("unknown key `{key}`; a map's YAML has {}", KEYS.join(", ")),
                ));
            };
            if let Some((first, _)) = found[k] {
                return Err(err(line, format!("`{key}` again (first on line {first})")));
            }
            if value.is_empty() {
                return Err(err(line, format!("`{key}` has no value")));
            }
            found[k] = Some((line, value));
        }
        let need =
            |k: usize| found[k].ok_or_else(|| MapError::Yaml(format!("no `{}` key", KEYS[k])));
        let (_, image) = need(0)?;
        let image = unquote(image).to_string();
        let (l, v) = need(1)?;
        let resolution = number(l, "resolution", v)?;
        if resolution <= 0.0 {
            return Err(err(l, format!("`resolution` is {v}; it must be above 0")));
        }
        let (l, v) = need(2)?;
        let origin = match v.strip_prefix('[').and_then(|v| v.strip_suffix(']')) {
            Some(list) => {
                let parts: Vec<&str> = list.split(',').map(str::trim).collect();
                if parts.len() != 3 {
                    return Err(err(l, format!("`origin` is {v}; it must be [x, y, yaw]")));
                }
                let mut o = [0.0; 3];
                for (slot, p) in o.iter_mut().zip(&parts) {
                    *slot = number(l, "origin", p)?;
                }
                o
            }
            None => {
                return Err(err(l, format!("`origin` is {v}; it must be [x, y, yaw]")));
            }
        };
        let (l, v) = need(3)?;
        let negate = match unquote(v) {
            "0" | "false" | "False" | "FALSE" => false,
            "1" | "true" | "True" | "TRUE" => true,
            _ => return Err(err(l, format!("`negate` is {v}; it must be 0 or 1"))),
        };
        let (lo, v) = need(4)?;
        let occupied_thresh = number(lo, "occupied_thresh", v)?;
        let (lf, v) = need(5)?;
        let free_thresh = number(lf, "free_thresh", v)?;
        for (line, key, t) in [
            (lo, "occupied_thresh", occupied_thresh),
            (lf, "free_thresh", free_thresh),
        ] {
            if !(0.0..=1.0).contains(&t) {
                return Err(err(
                    line,
                    format!("`{key}` is {t}; it must be within 0..=1"),
                ));
            }
        }
        if free_thresh >= occupied_thresh {
            return Err(MapError::Yaml(format!(
                "the thresholds are out of order: `free_thresh` {free_thresh} must be below `occupied_thresh` {occupied_thresh}"
            )));
        }
        let mode = match found[6] {
            None => Mode::Trinary,
            Some((l, v)) => match unquote(v) {
                "trinary" => Mode::Trinary,
                "scale" => Mode::Scale,
                "raw" => Mode::Raw,
                _ => {
                    return Err(err(
                        l,
                        format!("`mode` is {v}; it must be trinary, scale or raw"),
                    ))
                }
            },
        };
        Ok(Self {
            image,
            resolution,
            origin,
            negate,
            occupied_thresh,
            free_thresh,
            mode,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "image: lab.pgm  # the image\nresolution: 0.050000\n\
        origin: [-10.0, -10.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn map_savers_output_reads_with_the_default_mode() {
        let m = MapYaml::parse(GOOD).unwrap();
        assert_eq!(m.image, "lab.pgm");
        assert_eq!(m.resolution, 0.05);
        assert_eq!(m.origin, [-10.0, -10.0, 0.0]);
        assert!(!m.negate);
        assert_eq!((m.occupied_thresh, m.free_thresh), (0.65, 0.196));
        assert_eq!(m.mode, Mode::Trinary);
        let m = MapYaml::parse(&format!("---\n{GOOD}mode: scale\n")).unwrap();
        assert_eq!(m.mode, Mode::Scale);
        let m = MapYaml::parse(&GOOD.replace("lab.pgm", "\"my map#1.png\"")).unwrap();
        assert_eq!(m.image, "my map#1.png");
    }

    #[test]
    fn bad_yaml_says_which_line_and_why() {
        let e = |t: &str| MapYaml::parse(t).unwrap_err().to_string();
        assert_eq!(
            e(&GOOD.replace("0.65", "0.1")),
            "the thresholds are out of order: `free_thresh` 0.196 must be below `occupied_thresh` 0.1"
        );
        assert_eq!(
            e(&GOOD.replace("0.050000", "fine")),
            "line 2: `resolution` is \"fine\", not a number"
        );
        assert_eq!(
            e(&GOOD.replace("image: lab.pgm  # the image\n", "")),
            "no `image` key"
        );
        assert_eq!(
            e(&format!("{GOOD}colour: red\n")),
            "line 7: unknown key `colour`; a map's YAML has image, resolution, origin, negate, occupied_thresh, free_thresh, mode"
        );
        assert_eq!(
            e(&format!("{GOOD}negate: 1\n")),
            "line 7: `negate` again (first on line 4)"
        );
        assert_eq!(
            e(&GOOD.replace("[-10.0, -10.0, 0.0]", "[1, 2]")),
            "line 3: `origin` is [1, 2]; it must be [x, y, yaw]"
        );
        assert_eq!(
            e(&GOOD.replace("0.050000", "0")),
            "line 2: `resolution` is 0; it must be above 0"
        );
    }
}
