//! Design studies: `FIELD=V1,V2,...` sets a field of every scenario's `robot` or `world` to
//! each value in turn, and several such fields give their cross product.
//!
//! A value is set through the scenario's own serde types, never by editing text: the robot
//! (or world) is serialised to a RON [`Value`], the field is set in it, and it is read back
//! by the same `deny_unknown_fields` deserialiser a scenario file goes through, then the
//! whole scenario is validated as a file is. So an unknown field is refused naming the
//! fields there are, and a bad value gets the scenario file's own message. A start or goal
//! the new value makes illegal is no error: the planner reports it in the row (a reach too
//! short for the start stance is an answer of the study).
//!
//! Values are split at top-level commas only: `(0.0, -1.0),(0.0, -3.71)` is two tuples,
//! `"a,b"` one string.

use reach_core::{Robot, Scenario, ScenarioError, World};
use ron::Value;
use serde::de::value::{MapDeserializer, SeqDeserializer};
use serde::de::{Deserializer, IntoDeserializer, Visitor};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Most points (combinations of values) one study runs.
pub const MAX_POINTS: usize = 1000;

/// One varied field and its values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    /// The dotted path into the scenario, `robot.mass` or `world.grasp.mean` (a number
    /// indexes a tuple or list: `robot.gravity.1`).
    pub field: String,
    /// The values as given (each RON text, trimmed), in order.
    pub values: Vec<String>,
}

/// Why a varied field or value is refused.
#[derive(Debug, Error, PartialEq, Eq)]
#[error("`{arg}`: {message}")]
pub struct VaryError {
    /// The argument as given (`FIELD=V1,V2`), or the field for a refused value.
    pub arg: String,
    /// What is wrong.
    pub message: String,
}

/// A scenario of the study with the values it was given, one per varied field (none
/// without a study).
#[derive(Clone, Debug)]
pub struct Varied {
    /// The scenario with the values set.
    pub scenario: Scenario,
    /// The values, in the order of the varied fields.
    pub values: Vec<String>,
}

/// Splits `text` at its top-level commas: not inside `()`, `[]`, `{}`, or a `"..."` or
/// `'...'` literal (with backslash escapes). Each part is trimmed; an empty part, an
/// unclosed literal or unbalanced brackets are refused.
pub fn split_values(text: &str) -> Result<Vec<&str>, String> {
    let mut parts = Vec::new();
    let mut open: Vec<char> = Vec::new();
    let mut quote: Option<char> = None;
    let mut escaped = false;
    let mut start = 0;
    for (i, c) in text.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '(' => open.push(')'),
            '[' => open.push(']'),
            '{' => open.push('}'),
            // The guard pops: a closer that matches falls through to `_`.
            ')' | ']' | '}' if open.pop() != Some(c) => {
                return Err(format!("`{c}` at byte {i} closes nothing open"));
            }
            ',' if open.is_empty() => {
                parts.push(text[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    if let Some(q) = quote {
        return Err(format!("a {q}...{q} literal is not closed"));
    }
    if let Some(c) = open.last() {
        return Err(format!("a bracket is not closed (`{c}` missing)"));
    }
    parts.push(text[start..].trim());
    if let Some(k) = parts.iter().position(|p| p.is_empty()) {
        return Err(format!("value {} is empty", k + 1));
    }
    Ok(parts)
}

/// Parses `FIELD=V1,V2,...`: a dotted path under `robot.` or `world.`, and values that are
/// RON, none twice.
pub fn parse_vary(arg: &str) -> Result<Vary, VaryError> {
    let err = |message: String| VaryError {
        arg: arg.to_string(),
        message,
    };
    let Some((field, values)) = arg.split_once('=') else {
        return Err(err(
            "must be FIELD=V1,V2,... with FIELD a field of the scenario's `robot` or `world` \
             (for example robot.mass=5,10.4,20)"
                .into(),
        ));
    };
    let field = field.trim();
    let segments: Vec<&str> = field.split('.').collect();
    if !matches!(segments[0], "robot" | "world")
        || segments.len() < 2
        || segments
            .iter()
            .any(|s| s.trim().is_empty() || *s != s.trim())
    {
        return Err(err(format!(
            "`{field}` is not a field of the scenario's `robot` or `world`: give a dotted \
             path such as robot.mass, robot.gravity or world.grasp.mean"
        )));
    }
    let values = split_values(values).map_err(err)?;
    for (k, v) in values.iter().enumerate() {
        ron::from_str::<Value>(v)
            .map_err(|e| err(format!("`{v}` is not a RON value ({})", e.code)))?;
        if values[..k].contains(v) {
            return Err(err(format!("the value `{v}` is given twice")));
        }
    }
    Ok(Vary {
        field: field.to_string(),
        values: values.into_iter().map(String::from).collect(),
    })
}

/// The study's fields, `robot.mass x robot.gravity` (what a refused study names).
fn all_fields(varies: &[Vary]) -> String {
    varies
        .iter()
        .map(|v| v.field.as_str())
        .collect::<Vec<_>>()
        .join(" x ")
}

/// Checks a study's fields together: none twice, none inside another, at most
/// [`MAX_POINTS`] points.
pub fn check_fields(varies: &[Vary]) -> Result<(), VaryError> {
    for (i, a) in varies.iter().enumerate() {
        for b in &varies[..i] {
            let inside = |x: &str, y: &str| x == y || x.starts_with(&format!("{y}."));
            if inside(&a.field, &b.field) || inside(&b.field, &a.field) {
                let message = if a.field == b.field {
                    "is varied twice: vary each field once".to_string()
                } else {
                    format!("overlaps `{}`, also varied: vary one of them", b.field)
                };
                return Err(VaryError {
                    arg: a.field.clone(),
                    message,
                });
            }
        }
    }
    let points = varies
        .iter()
        .try_fold(1usize, |n, v| n.checked_mul(v.values.len()));
    if points.is_none_or(|n| n > MAX_POINTS) {
        return Err(VaryError {
            arg: all_fields(varies),
            message: format!("more than {MAX_POINTS} combinations of values"),
        });
    }
    Ok(())
}

/// Checks that `scenarios` at every point of the study are at most
/// [`MAX_SCENARIOS`](crate::source::MAX_SCENARIOS) scenarios to run (a shard counts its own
/// block), before any is loaded.
pub fn check_size(scenarios: usize, varies: &[Vary]) -> Result<(), VaryError> {
    let points: usize = varies.iter().map(|v| v.values.len()).product();
    let max = crate::source::MAX_SCENARIOS;
    if scenarios.saturating_mul(points) > max {
        return Err(VaryError {
            arg: all_fields(varies),
            message: format!(
                "{scenarios} scenarios at {points} points are more than {max} to run at once: \
                 run it in shards (--shard I/N)"
            ),
        });
    }
    Ok(())
}

/// The study's points, as indices into each field's values: the cross product with the
/// first field outermost and each field's values in the order given (`[]` once, without a
/// study).
pub fn points(varies: &[Vary]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = vec![Vec::new()];
    for v in varies {
        out = out
            .into_iter()
            .flat_map(|p| {
                (0..v.values.len()).map(move |k| {
                    let mut q = p.clone();
                    q.push(k);
                    q
                })
            })
            .collect();
    }
    out
}

/// Every scenario at every point, scenario-major (a shard's block of scenarios carries all
/// its points, so shards still concatenate in order), each checked as a file is.
pub fn expand(scenarios: Vec<Scenario>, varies: &[Vary]) -> Result<Vec<Varied>, VaryError> {
    let points = points(varies);
    let mut out = Vec::with_capacity(scenarios.len() * points.len());
    for sc in scenarios {
        for p in &points {
            let mut s = sc.clone();
            let mut values = Vec::with_capacity(p.len());
            for (v, &k) in varies.iter().zip(p) {
                let text = &v.values[k];
                let value = ron::from_str::<Value>(text).map_err(|e| VaryError {
                    arg: v.field.clone(),
                    message: format!("`{text}` is not a RON value ({})", e.code),
                })?;
                s = set_field(&s, &v.field, value).map_err(|message| VaryError {
                    arg: format!("{}={text}", v.field),
                    message,
                })?;
                values.push(text.clone());
            }
            out.push(Varied {
                scenario: s,
                values,
            });
        }
    }
    Ok(out)
}

/// `scenario` with the field at the dotted path `field` (under `robot.` or `world.`) set to
/// `value`, read back through the scenario's types and validated as a scenario file is
/// (a start or goal made illegal passes: the planner reports it). The error is one
/// sentence naming the field.
pub fn set_field(scenario: &Scenario, field: &str, value: Value) -> Result<Scenario, String> {
    let segments: Vec<&str> = field.split('.').collect();
    let (head, path) = segments.split_first().ok_or("no field named")?;
    let mut sc = scenario.clone();
    let mut root = match *head {
        "robot" => to_value(&sc.robot),
        "world" => to_value(&sc.world),
        _ => return Err(format!("`{field}` is not under `robot` or `world`")),
    };
    let created = set_in(&mut root, head, path, value)?;
    let read_err = |e: ron::Error| -> String {
        match e {
            ron::Error::NoSuchStructField {
                expected, found, ..
            } => {
                // Only keys this call added can be unknown: the first added one that is.
                let at = path
                    .iter()
                    .enumerate()
                    .skip(path.len() - created)
                    .find(|(_, s)| **s == found)
                    .map_or(path.len() - 1, |(i, _)| i);
                let parent = segments[..=at].join(".");
                format!(
                    "`{parent}` has no field `{found}`; its fields are {}",
                    expected
                        .iter()
                        .map(|f| format!("`{f}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
            e => format!("`{field}` cannot take that value: {e}"),
        }
    };
    match *head {
        "robot" => sc.robot = Robot::deserialize(Implicit(root)).map_err(read_err)?,
        _ => sc.world = World::deserialize(Implicit(root)).map_err(read_err)?,
    }
    match sc.validate(&sc.name) {
        Ok(())
        | Err(ScenarioError::IllegalStart { .. })
        | Err(ScenarioError::IllegalGoal { .. }) => Ok(sc),
        Err(e) => Err(e.to_string()),
    }
}

/// A value of the scenario's types as a RON [`Value`] (structs become maps by field name).
fn to_value<T: Serialize>(t: &T) -> Value {
    let text = ron::to_string(t).expect("scenario parts serialise");
    ron::from_str(&text).expect("RON reads back what it wrote")
}

/// Sets `path` (below `at`, named for errors) in `v` to `value`; returns how many keys at
/// the end of the path it had to add (absent optional fields and their fields).
fn set_in(v: &mut Value, at: &str, path: &[&str], value: Value) -> Result<usize, String> {
    let Some((key, rest)) = path.split_first() else {
        *v = value;
        return Ok(0);
    };
    // Through a `Some`, and an empty struct (written `()`) is a struct without fields.
    let mut v = v;
    while let Value::Option(Some(inner)) = v {
        v = inner;
    }
    if matches!(v, Value::Unit | Value::Option(None)) {
        *v = Value::Map(Default::default());
    }
    let here = format!("{at}.{key}");
    match v {
        Value::Map(m) => {
            let k = Value::String((*key).to_string());
            // Field order does not matter to the deserialiser.
            let (mut inner, added) = match m.remove(&k) {
                Some(inner) => (inner, 0),
                None => (Value::Unit, rest.len() + 1),
            };
            let deeper = set_in(&mut inner, &here, rest, value)?;
            m.insert(k, inner);
            Ok(added.max(deeper))
        }
        Value::Seq(s) => {
            let n = s.len();
            let inner = key
                .parse::<usize>()
                .ok()
                .and_then(|i| s.get_mut(i))
                .ok_or_else(|| {
                    format!("`{at}` holds {n} values: `{key}` must be an index from 0 to {n}, exclusive")
                })?;
            set_in(inner, &here, rest, value)
        }
        _ => Err(format!("`{at}` is a single value, with no field `{key}`")),
    }
}

/// A [`Value`] read as a scenario file is read: with RON's implicit `Some`, so an optional
/// field takes a bare value (ron's own [`Value`] deserialiser wants `Some(...)`).
struct Implicit(Value);

impl<'de> IntoDeserializer<'de, ron::Error> for Implicit {
    type Deserializer = Self;
    fn into_deserializer(self) -> Self {
        self
    }
}

impl<'de> Deserializer<'de> for Implicit {
    type Error = ron::Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ron::Error> {
        match self.0 {
            Value::Map(m) => {
                let mut d =
                    MapDeserializer::new(m.into_iter().map(|(k, v)| (Implicit(k), Implicit(v))));
                let out = visitor.visit_map(&mut d)?;
                d.end()?;
                Ok(out)
            }
            Value::Seq(s) => {
                let mut d = SeqDeserializer::new(s.into_iter().map(Implicit));
                let out = visitor.visit_seq(&mut d)?;
                d.end()?;
                Ok(out)
            }
            Value::Option(Some(v)) => visitor.visit_some(Implicit(*v)),
            v => v.deserialize_any(visitor),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ron::Error> {
        match self.0 {
            Value::Option(None) => visitor.visit_none(),
            Value::Option(Some(v)) => visitor.visit_some(Implicit(*v)),
            v => visitor.visit_some(Implicit(v)),
        }
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, ron::Error> {
        match self.0 {
            Value::Unit => Implicit(Value::Map(Default::default())).deserialize_any(visitor),
            v => Implicit(v).deserialize_any(visitor),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
        byte_buf unit unit_struct newtype_struct seq tuple tuple_struct map enum
        identifier ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SC: &str = r#"Scenario(
        name: "t",
        world: (width: 10, height: 10, obstacles: [(min: (4, 4), max: (6, 6))]),
        robot: (max_reach: 5.0),
        start: (body: (1, 1)),
        goal: (body: (8, 8)),
    )"#;

    fn sc() -> Scenario {
        Scenario::from_ron(SC, "t").unwrap()
    }

    fn set(field: &str, v: &str) -> Result<Scenario, String> {
        set_field(&sc(), field, ron::from_str(v).unwrap())
    }

    #[test]
    fn values_split_at_top_level_commas_only() {
        assert_eq!(split_values("5, 10.4 ,20").unwrap(), ["5", "10.4", "20"]);
        assert_eq!(
            split_values("(0.0,-1.0),(0.0, -3.71)").unwrap(),
            ["(0.0,-1.0)", "(0.0, -3.71)"]
        );
        assert_eq!(
            split_values("((1,2),[3,(4,5)]),{\"a\":(1,2)}").unwrap(),
            ["((1,2),[3,(4,5)])", "{\"a\":(1,2)}"]
        );
        assert_eq!(
            split_values(r#""a,b","c\",)d",',' "#).unwrap(),
            [r#""a,b""#, r#""c\",)d""#, "','"]
        );
        assert_eq!(split_values("5,,6").unwrap_err(), "value 2 is empty");
        assert_eq!(split_values("").unwrap_err(), "value 1 is empty");
        assert_eq!(
            split_values("(1,2").unwrap_err(),
            "a bracket is not closed (`)` missing)"
        );
        assert_eq!(
            split_values("(1,2]").unwrap_err(),
            "`]` at byte 4 closes nothing open"
        );
        assert_eq!(
            split_values("\"a,b").unwrap_err(),
            "a \"...\" literal is not closed"
        );
    }

    #[test]
    fn an_argument_is_a_robot_or_world_field_and_ron_values() {
        let v = parse_vary("robot.gravity=(0.0,-1.0),(0.0,-3.71)").unwrap();
        assert_eq!(v.field, "robot.gravity");
        assert_eq!(v.values, ["(0.0,-1.0)", "(0.0,-3.71)"]);
        let e = |a: &str| parse_vary(a).unwrap_err().to_string();
        assert!(
            e("robot.mass").contains("must be FIELD=V1,V2"),
            "{}",
            e("robot.mass")
        );
        assert!(e("name=a").contains("is not a field of the scenario's `robot` or `world`"));
        assert!(e("robot=5").contains("is not a field"));
        assert!(e("robot..mass=5").contains("is not a field"));
        assert_eq!(
            e("robot.mass=5,5"),
            "`robot.mass=5,5`: the value `5` is given twice"
        );
        assert!(
            e("robot.mass=5,@").contains("`@` is not a RON value"),
            "{}",
            e("robot.mass=5,@")
        );
    }

    #[test]
    fn fields_once_and_points_in_order() {
        let a = parse_vary("robot.mass=1,2").unwrap();
        let b = parse_vary("world.grasp.mean=10,20,30").unwrap();
        assert_eq!(
            points(&[a.clone(), b.clone()]),
            [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2]]
        );
        assert_eq!(points(&[]), [Vec::<usize>::new()]);
        assert!(check_fields(&[a.clone(), b.clone()]).is_ok());
        let g = parse_vary("robot.gravity=(0.0,-1.0)").unwrap();
        let g1 = parse_vary("robot.gravity.1=-1.0").unwrap();
        assert_eq!(
            check_fields(&[g, g1]).unwrap_err().to_string(),
            "`robot.gravity.1`: overlaps `robot.gravity`, also varied: vary one of them"
        );
        assert!(check_fields(&[a.clone(), a.clone()]).is_err());
        assert!(check_size(50_000, std::slice::from_ref(&a)).is_ok());
        assert_eq!(
            check_size(50_001, &[a]).unwrap_err().to_string(),
            "`robot.mass`: 50001 scenarios at 2 points are more than 100000 to run at once: \
             run it in shards (--shard I/N)"
        );
    }

    #[test]
    fn a_field_is_set_through_the_scenario_types() {
        let s = set("robot.mass", "5").unwrap();
        assert_eq!(s.robot.motion.mass, Some(5.0));
        let s = set_field(&s, "robot.gravity", ron::from_str("(0.0, -3.71)").unwrap()).unwrap();
        assert_eq!(s.robot.motion.gravity, Some([0.0, -3.71]));
        let s = set_field(&s, "robot.gravity.1", ron::from_str("-1.0").unwrap()).unwrap();
        assert_eq!(s.robot.motion.gravity, Some([0.0, -1.0]));
        assert_eq!(s.robot.motion.mass, Some(5.0));
        assert_eq!(set("robot.max_reach", "4").unwrap().robot.max_reach, 4.0);
        // An absent optional struct is made, its other fields at their defaults.
        let g = set("world.grasp.mean", "12.5")
            .unwrap()
            .world
            .grasp
            .unwrap();
        assert_eq!((g.mean, g.sd), (Some(12.5), None));
        let g = set("world.grasp", "(mean: 20, sd: 4)")
            .unwrap()
            .world
            .grasp
            .unwrap();
        assert_eq!((g.mean, g.sd), (Some(20.0), Some(4.0)));
        // The rest of the scenario is unchanged.
        let s = set("robot.mass", "10.4").unwrap();
        assert_eq!(
            (s.world.clone(), s.start, s.goal),
            (sc().world, sc().start, sc().goal)
        );
    }

    #[test]
    fn unknown_fields_and_bad_values_are_refused_naming_the_field() {
        let robot_fields = "`max_reach`, `boom_min`, `boom_max`, `extend_speed`, \
            `extend_accel`, `swivel_rate`, `swivel_accel`, `body_speed`, `body_accel`, \
            `grasp_s`, `release_s`, `tension_min`, `tension_min_stepping`, `tension_max`, \
            `load`, `mass`, `gravity`";
        assert_eq!(
            set("robot.masss", "5").unwrap_err(),
            format!("`robot` has no field `masss`; its fields are {robot_fields}")
        );
        assert_eq!(
            set("world.grasp.meen", "5").unwrap_err(),
            "`world.grasp` has no field `meen`; its fields are `mean`, `sd`, `cells`"
        );
        assert_eq!(
            set("world.rock.mean", "5").unwrap_err(),
            "`world` has no field `rock`; its fields are `width`, `height`, `obstacles`, \
             `anchors`, `stations`, `grasp`"
        );
        assert_eq!(
            set("robot.max_reach.x", "5").unwrap_err(),
            "`robot.max_reach` is a single value, with no field `x`"
        );
        assert_eq!(
            set("robot.mass", "-5").unwrap_err(),
            "t: `robot.mass` is -5; it must be from 0 to 1e6 kg"
        );
        let e = set("robot.mass", "(1, 2)").unwrap_err();
        assert!(
            e.starts_with("`robot.mass` cannot take that value: "),
            "{e}"
        );
        // A start made illegal is the planner's to report, not an error.
        assert!(set("robot.max_reach", "1.5").is_ok());
    }
}
