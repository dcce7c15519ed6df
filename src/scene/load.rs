//! Scene files: TOML text → [`Scene`], with errors that name the line.
//!
//! Input: a path or TOML text. Output: a validated [`Scene`]. Syntax,
//! unknown keys, wrong types and vectors of the wrong length are reported
//! while parsing, with the line of the offending value; values that parse
//! but make no sense (a negative scale, NaN, a zero directional light) are reported
//! here with their key.

use std::path::Path;

use super::{LightKind, Scene};
use crate::error::{Error, inf_note};

/// The largest scene file read (16 MiB; a scene is a few hundred bytes).
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// Read and parse a scene file.
pub fn load(path: &Path) -> Result<Scene, Error> {
    let bytes = crate::error::read_input(path, "scene", MAX_SCENE_BYTES)?;
    let text = String::from_utf8(bytes).map_err(|e| Error::Input {
        path: path.to_path_buf(),
        line: Some(crate::error::line_at(e.as_bytes(), e.utf8_error().valid_up_to())),
        why: "cannot read scene: the file is not UTF-8 text".into(),
    })?;
    let mut scene = parse(&text, path)?;
    scene.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    if let Some(o) = &mut scene.origin.0 {
        o.base_dir.clone_from(&scene.base_dir);
    }
    Ok(scene)
}

/// An OBJ file the scene names but that is not there: the
/// scene's error, at the line that names it (the OBJ's own errors name
/// the OBJ). Called where the scene's meshes are used — not when `--mesh`
/// replaces them.
pub fn check_obj_paths(scene: &Scene) -> Result<(), Error> {
    let missing = scene.objects.iter().enumerate().find_map(|(i, o)| {
        let m = super::MeshSpec::parse(&o.mesh).ok()?.missing(&scene.base_dir)?;
        let tried = crate::error::shown(&std::path::absolute(&m.full).unwrap_or(m.full));
        Some(match m.bare {
            true => format!(
                "object[{i}].mesh: no such file {}, and not a built-in mesh {BUILT_IN}; looked for {tried}",
                crate::error::shown(Path::new(&o.mesh))
            ),
            false => format!("object[{i}].mesh: no such file {tried}"),
        })
    });
    // At its line in the text as read (a scene from a pipe cannot be read
    // again).
    missing.map_or(Ok(()), |why| Err(scene.scene_error(why)))
}

/// The built-in meshes, as a refusal of another name lists them.
pub const BUILT_IN: &str = "(cube, sphere[:SxT], torus[:MxN])";

/// Parse scene text; `path` names it in errors.
pub fn parse(text: &str, path: &Path) -> Result<Scene, Error> {
    let input = |line: Option<usize>, why: String| Error::Input {
        path: path.to_path_buf(),
        line,
        why,
    };
    // The document with its spans, parsed once for the checks serde's
    // derive cannot make (`None`: a syntax error, which serde reports).
    let doc = toml::de::DeTable::parse(text).ok();
    let doc = doc.as_ref().map(|d| d.get_ref());
    if let Some((why, at)) = doc.and_then(misshapen_table) {
        return Err(input(Some(crate::error::line_at(text.as_bytes(), at)), why));
    }
    let mut scene: Scene = toml::from_str(text).map_err(|e| {
        let mut why = plain(e.message().trim());
        // The object past the cap names itself (its line is not the
        // error's span, the whole array's).
        let line = match why.starts_with("object[") {
            true => key_line(text, &why),
            false => e.span().map(|s| crate::error::line_at(text.as_bytes(), s.start)),
        };
        // A date-time is handed to serde as a map: name it as TOML does.
        // (A real table there starts with `{`, or is a section.)
        if why.contains("invalid type: map")
            && e.span()
                .and_then(|s| text.get(s))
                .is_some_and(|v| v.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        {
            why = why.replace("invalid type: map", "invalid type: date-time");
        }
        // The parser names a duplicate's place, not the key: take it from
        // the text there.
        if why == "duplicate key"
            && let Some(key) = e
                .span()
                .and_then(|s| text.get(s))
                .map(str::trim)
                .filter(|k| !k.is_empty())
        {
            why = format!("duplicate key `{key}`");
        }
        input(line, why)
    })?;
    // A file that writes no object gets the classic cube; one that writes
    // `object = []` asked for none, and gets an empty scene.
    let writes_objects = doc.is_some_and(|d| d.iter().any(|(k, _)| k.get_ref() == "object"));
    if scene.objects.is_empty() && !writes_objects {
        scene.objects = Scene::default().objects;
    }
    let at_key = |why: String| input(key_line(text, &why), why);
    validate(&scene).map_err(at_key)?;
    if let Some(why) = doc.and_then(|d| inapplicable_light_key(d, scene.light.kind)) {
        return Err(at_key(why));
    }
    scene.light.direction = reduced(scene.light.direction);
    scene.origin = super::Origin(Some(super::Read {
        path: path.to_path_buf(),
        text: text.into(),
        meshes: scene.objects.iter().map(|o| o.mesh.clone()).collect(),
        base_dir: scene.base_dir.clone(),
    }));
    Ok(scene)
}

/// A light key the file writes that the light's kind does not read:
/// `direction` on a point light, `position` or `attenuation` on a
/// directional one. Each was ignored, which hid a missing or wrong `kind`.
/// (The camera's `fov_y` and `height` may both be written, as DESIGN §7's
/// example of the defaults does.)
fn inapplicable_light_key(doc: &toml::de::DeTable<'_>, kind: LightKind) -> Option<String> {
    let written = |key: &str| locate(doc, key).1;
    match kind {
        LightKind::Point if written("light.direction") => Some(
            "light.direction does not apply to a point light (kind = \"point\", the default): \
             it is the way a directional light travels; write kind = \"directional\", or remove it"
                .into(),
        ),
        LightKind::Directional if written("light.position") => Some(
            "light.position does not apply to a directional light, which has no position, only \
             light.direction; write kind = \"point\", or remove it"
                .into(),
        ),
        LightKind::Directional if written("light.attenuation") => Some(
            "light.attenuation does not apply to a directional light, which has no distance to \
             fall off with (f_att = 1); write kind = \"point\", or remove it"
                .into(),
        ),
        _ => None,
    }
}

/// A section written as something other than a table: `camera`, `light`,
/// each `object` and its `material` must be tables. serde would also read
/// a table's keys from an array, by position (`camera = ["orthographic"]`,
/// extra values dropped), which gets past the checks of unknown and
/// inapplicable keys. Returns the message and the value's byte offset.
fn misshapen_table(doc: &toml::de::DeTable<'_>) -> Option<(String, usize)> {
    use toml::de::DeValue;
    let kind = |v: &DeValue<'_>| match v {
        DeValue::Table(_) => None,
        // `[[camera]]`: the keys are named, there is one table too many.
        DeValue::Array(items)
            if !items.is_empty() && items.iter().all(|i| matches!(i.get_ref(), DeValue::Table(_))) =>
        {
            Some("an array of tables (a [[…]] section); write one [section]")
        }
        DeValue::Array(_) => Some("an array; write its keys by name"),
        _ => Some("a single value"),
    };
    let refuse = |key: &str, how: &str, got: &str, at: usize| {
        Some((format!("{key}: expected a table ({how}), got {got}"), at))
    };
    for (k, v) in doc {
        let name: &str = k.get_ref();
        match (name, v.get_ref()) {
            ("camera" | "light", value) => {
                if let Some(got) = kind(value) {
                    return refuse(name, &format!("a [{name}] section"), got, v.span().start);
                }
            }
            ("object", DeValue::Array(items)) => {
                for (i, item) in items.iter().enumerate() {
                    let DeValue::Table(object) = item.get_ref() else {
                        let got = kind(item.get_ref()).unwrap_or("a single value");
                        return refuse(
                            &format!("object[{i}]"),
                            "an [[object]] section",
                            got,
                            item.span().start,
                        );
                    };
                    let material = object.iter().find(|(mk, _)| mk.get_ref() == "material");
                    if let Some((_, m)) = material
                        && let Some(got) = kind(m.get_ref())
                    {
                        let key = format!("object[{i}].material");
                        return refuse(&key, "an [object.material] section", got, m.span().start);
                    }
                }
            }
            _ => {}
        }
    }
    None
}

/// A parse message in the file's terms rather than Rust's: TOML has
/// numbers and arrays, not `f32` and sequences, and an integer past 64
/// bits (which the parser holds as `i128`) is one no number field takes.
fn plain(message: &str) -> String {
    [
        ("expected f32", "expected a number"),
        (
            " as i128,",
            " (past TOML's 64-bit integers; a float such as 1e23 is read),",
        ),
        ("expected u32", "expected a whole number"),
        ("expected a sequence", "expected an array"),
        ("floating point", "number"),
        ("type: sequence", "type: array"),
    ]
    .iter()
    .fold(message.to_string(), |m, (rust, toml)| m.replace(rust, toml))
}

/// The line of the key a validation message starts with (a path such as
/// `object[1].material.color`), found in the parsed document's spans — the
/// second object's key, not the first line that names one like it. A key
/// the file does not write (its default failed) gives the line of another
/// key the message names that the file does write (`camera.target: must
/// differ from camera.position` with only `position` written), else the
/// nearest enclosing table the file writes; a path it cannot follow, none.
pub(crate) fn key_line(text: &str, why: &str) -> Option<usize> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    let first = why.split([' ', ':']).next()?;
    let (at, written) = locate(doc.get_ref(), first);
    let at = if written {
        at
    } else {
        why.split([' ', ':', ',', '(', ')'])
            .skip(1)
            .filter(|w| w.contains('.') && w.chars().next().is_some_and(char::is_alphabetic))
            .find_map(|other| match locate(doc.get_ref(), other) {
                (Some(a), true) => Some(a),
                _ => None,
            })
            .or(at)
    };
    at.map(|a| crate::error::line_at(text.as_bytes(), a))
}

/// Where `path`'s key is (or the deepest enclosing key the document
/// writes), and whether the document writes the key itself.
fn locate(doc: &toml::de::DeTable<'_>, path: &str) -> (Option<usize>, bool) {
    use toml::de::DeValue;
    let mut table = doc;
    let mut at = None;
    let segs: Vec<&str> = path.split('.').collect();
    for (n, seg) in segs.iter().enumerate() {
        let (name, index) = match seg.split_once('[') {
            Some((name, i)) => match i.trim_end_matches(']').parse::<usize>() {
                Ok(i) => (name, Some(i)),
                Err(_) => return (None, false),
            },
            None => (*seg, None),
        };
        let Some((key, mut value)) = table.iter().find(|(k, _)| k.get_ref() == name) else {
            return (at, false);
        };
        at = Some(key.span().start);
        if let Some(i) = index {
            let DeValue::Array(items) = value.get_ref() else {
                return (at, false);
            };
            let Some(item) = items.get(i) else {
                return (at, false);
            };
            value = item;
            at = Some(item.span().start);
        }
        match value.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return (at, n + 1 == segs.len()),
        }
    }
    (at, true)
}

/// A light direction whose squared length would overflow or underflow
/// `f32` (components near 10¹⁹ or 10⁻¹⁹, where shading's normalisation
/// gives zero and the light went dark), reduced as
/// [`crate::camera::direction`] reduces a view direction: scaled to its
/// largest component, then normalised (here always, where that function
/// first tries without, which a subnormal square survives inexactly). Any other keeps its bits, so
/// ordinary scenes draw as before.
fn reduced(d: [f32; 3]) -> [f32; 3] {
    let v = glam::Vec3::from(d);
    if (1e-30..=1e30).contains(&v.length_squared()) {
        return d;
    }
    (v / v.abs().max_element())
        .try_normalize()
        .map_or(d, |u| u.to_array())
}

/// The largest magnitude of a point light's coordinate: within it, the
/// squared distance to any point as far out (`3·(2·10¹⁸)²`, 1.2·10³⁷)
/// stays finite in `f32`. Beyond it, shading's distances overflow and the
/// light falls back to the surface normal (a highlight where none is). A
/// light that far lights a scene as a directional light does.
pub const MAX_LIGHT_COORDINATE: f32 = 1e18;

fn finite(v: &[f32]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Semantic checks; the message starts with the key's path.
fn validate(s: &Scene) -> Result<(), String> {
    crate::camera::validate(&s.camera).map_err(|e| e.to_string())?;
    let l = &s.light;
    for (k, v) in [
        ("light.position", l.position),
        ("light.direction", l.direction),
        ("light.ambient", l.ambient),
        ("light.diffuse", l.diffuse),
        ("light.specular", l.specular),
        ("light.attenuation", l.attenuation),
    ] {
        if !finite(&v) {
            return Err(format!("{k} must be finite, got {v:?}{}", inf_note(&v)));
        }
    }
    for (k, v) in [
        ("light.ambient", l.ambient),
        ("light.diffuse", l.diffuse),
        ("light.specular", l.specular),
    ] {
        if v.iter().any(|&x| x < 0.0) {
            return Err(format!("{k} must not be negative, got {v:?}"));
        }
    }
    if l.attenuation.iter().any(|&c| c < 0.0) || l.attenuation.iter().all(|&c| c == 0.0) {
        return Err(format!(
            "light.attenuation needs c0, c1, c2 ≥ 0 and not all zero, got {:?}",
            l.attenuation
        ));
    }
    if l.kind == LightKind::Point && l.position.iter().any(|x| x.abs() > MAX_LIGHT_COORDINATE) {
        let [x, y, z] = l.position;
        return Err(format!(
            "light.position must be within ±{MAX_LIGHT_COORDINATE:e} on each axis (beyond it squared \
             distances overflow f32), got {:?}; a light that far lights the scene as a directional \
             one: kind = \"directional\", direction = [{:?}, {:?}, {:?}]",
            // `0 − x`, not `−x`: no `-0.0` in the suggestion.
            l.position,
            0.0 - x,
            0.0 - y,
            0.0 - z
        ));
    }
    if l.kind == LightKind::Directional && l.direction.iter().all(|&x| x == 0.0) {
        return Err("light.direction of a directional light must not be zero".into());
    }
    // The caps before anything else about objects: past the object cap,
    // nothing more is looked at.
    super::check_totals(
        s.objects
            .iter()
            .map(|o| super::MeshSpec::parse(&o.mesh).ok().and_then(|m| m.triangles())),
    )?;
    for (i, o) in s.objects.iter().enumerate() {
        let at = |k: &str| format!("object[{i}].{k}");
        for (k, v) in [
            ("position", o.position),
            ("rotation", o.rotation),
            ("spin", o.spin),
        ] {
            if !finite(&v) {
                return Err(format!("{} must be finite, got {v:?}{}", at(k), inf_note(&v)));
            }
        }
        if !(o.scale.is_finite() && o.scale >= 0.0) {
            return Err(format!(
                "{} must be a finite number ≥ 0, got {}{}",
                at("scale"),
                o.scale,
                inf_note(&[o.scale])
            ));
        }
        let m = &o.material;
        for (k, v) in [
            ("color", m.color),
            ("ambient", m.ambient),
            ("diffuse", m.diffuse),
            ("specular", m.specular),
        ] {
            if !finite(&v) || v.iter().any(|&x| x < 0.0) {
                return Err(format!(
                    "{} must be finite and ≥ 0, got {v:?}{}",
                    at(&format!("material.{k}")),
                    inf_note(&v)
                ));
            }
        }
        if !(m.shininess.is_finite() && m.shininess >= 0.0) {
            return Err(format!(
                "{} must be finite and ≥ 0, got {}{}",
                at("material.shininess"),
                m.shininess,
                inf_note(&[m.shininess])
            ));
        }
        super::MeshSpec::parse(&o.mesh).map_err(|e| match e {
            Error::Invalid { why, .. } => format!("{}: {why}", at("mesh")),
            e => format!("{}: {e}", at("mesh")),
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> (Option<usize>, String) {
        match parse(text, Path::new("s.toml")) {
            Err(Error::Input { line, why, .. }) => (line, why),
            other => panic!("expected an input error, got {other:?}"),
        }
    }

    /// A number past f32's range reads as `inf`: the message shows `inf`
    /// where the file wrote `1e39`, and says why; a written `inf` is told
    /// the same.
    #[test]
    fn a_number_past_f32_is_said_to_read_as_inf() {
        for text in [
            "[camera]\nposition = [1e39, 0.0, 6.0]\n",
            "[light]\nambient = [1e39, 0.0, 0.0]\n",
            "[[object]]\nposition = [0.0, -1e40, 0.0]\n",
            "[[object]]\nscale = 1e39\n",
            "[[object]]\n[object.material]\nshininess = 1e39\n",
        ] {
            let (line, why) = err(text);
            assert!(line.is_some(), "{text}");
            assert!(
                why.contains("past ±3.4e38, f32's range, reads as inf"),
                "{text}: {why}"
            );
        }
        let (_, why) = err("[camera]\nposition = [nan, 0.0, 6.0]\n");
        assert!(!why.contains("reads as inf"), "NaN is not a large number: {why}");
    }

    #[test]
    fn a_date_where_a_number_goes_is_called_a_date_time() {
        for value in ["1979-05-27", "1979-05-27T07:32:00Z", "07:32:00"] {
            let (line, why) = err(&format!("[camera]\nfov_y = {value}\n"));
            assert_eq!(line, Some(2), "{value}: {why}");
            assert!(
                why.contains("invalid type: date-time, expected a number"),
                "{value}: {why}"
            );
        }
        let (_, why) = err("[camera]\nfov_y = { a = 1 }\n");
        assert!(why.contains("invalid type: map"), "a table stays a map: {why}");
    }

    #[test]
    fn an_integer_past_64_bits_is_explained_in_toml_terms() {
        let (line, why) = err("[camera]\nfov_y = 100000000000000000000000\n");
        assert_eq!(line, Some(2));
        assert!(!why.contains("i128"), "{why}");
        assert!(why.contains("64-bit integers"), "{why}");
    }

    /// serde reads a struct from an array by position; a scene's sections
    /// must be tables, so that every key is written by name and checked.
    #[test]
    fn sections_written_as_arrays_are_refused_at_their_line() {
        for (text, line, key, got) in [
            ("camera = [\"orthographic\"]\n", 1, "camera", "an array"),
            (
                "# x\n\nlight = [\"directional\", [1.0, 1.0, 1.0]]\n",
                3,
                "light",
                "an array",
            ),
            ("object = [[\"sphere\"]]\n", 1, "object[0]", "an array"),
            (
                "[[object]]\nmaterial = [[1.0, 0.0, 0.0]]\n",
                2,
                "object[0].material",
                "an array",
            ),
            (
                "[[object]]\n[[object.material]]\ncolor = [1.0, 0.0, 0.0]\n",
                2,
                "object[0].material",
                "an array",
            ),
            ("camera = 5\n", 1, "camera", "a single value"),
            ("[[camera]]\nfov_y = 50.0\n", 1, "camera", "an array of tables"),
        ] {
            let (at, why) = err(text);
            assert_eq!(at, Some(line), "{text:?}: {why}");
            assert!(
                why.starts_with(&format!("{key}: expected a table")),
                "{text:?}: {why}"
            );
            assert!(why.contains(got), "{text:?}: {why}");
        }
        // Tables, inline or not, are read as before.
        for text in [
            "[camera]\nfov_y = 50.0\n[[object]]\nmesh = \"sphere\"\n[object.material]\ncolor = [1.0, 0.5, 0.5]\n",
            "camera = { fov_y = 50.0 }\nobject = [{ mesh = \"torus\", material = { color = [1.0, 0.0, 0.0] } }]\n",
        ] {
            let scene = parse(text, Path::new("s.toml")).unwrap();
            assert_eq!(scene.camera.fov_y, 50.0);
            assert_eq!(scene.objects[0].material.color[0], 1.0);
        }
    }

    #[test]
    fn the_design_example_parses_to_the_defaults() {
        let text = r#"
[camera]
projection = "perspective"
position = [0.0, 0.0, 6.0]
fov_y = 45.0
[light]
kind = "point"
position = [4.0, 5.0, 6.0]
[[object]]
mesh = "cube"
spin = [0.0, 40.0, 0.0]
[object.material]
color = [0.25, 0.5, 1.0]
shininess = 32.0
"#;
        let s = parse(text, Path::new("s.toml")).unwrap();
        assert_eq!(s, Scene::default());
        assert_eq!(parse("", Path::new("e.toml")).unwrap(), Scene::default());
    }

    /// No object written is the classic cube; `object = []` is no object,
    /// and such a scene renders blank, its plan saying why nothing runs.
    #[test]
    fn an_explicitly_empty_scene_stays_empty() {
        assert_eq!(
            parse("[camera]\nfov_y = 45.0\n", Path::new("c.toml"))
                .unwrap()
                .objects
                .len(),
            1
        );
        let empty = parse("object = []\n", Path::new("e.toml")).unwrap();
        assert!(empty.objects.is_empty());
        let opts = crate::pipeline::RenderOptions::default();
        let mut r = crate::pipeline::Renderer::new(8, 4, &opts).unwrap();
        let info = r.render(&empty, &[], 0.0, &opts).unwrap();
        assert_eq!((info.stats.triangles, info.counters.samples_shaded), (0, 0));
        assert!(r.grid().lines().iter().all(|l| l.trim().is_empty()));
        assert!(
            info.plan
                .explain()
                .contains("depth_test:            off — the scene has no objects")
        );
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(err("[camera]\nfov_y = 45.0\nbogus = 1\n").0, Some(3));
        let (line, why) = err("[camera]\nposition = [1.0, 2.0]\n");
        assert_eq!(line, Some(2));
        assert!(why.contains("3 numbers"), "{why}");
        assert_eq!(err("[camera]\nfov_y = \"wide\"\n").0, Some(2));
        assert_eq!(err("[camera\n").0, Some(1));
        assert_eq!(
            err("[camera]\nfov_y = 45.0\nfov_y = 50.0\n"),
            (Some(3), "duplicate key `fov_y`".into())
        );
        let (line, why) = err("[camera]\nnear = 1.0\nfar = 0.5\n");
        assert!(why.starts_with("camera.far"), "{why}");
        assert_eq!(line, Some(3));
        let (line, why) = err("[[object]]\nmesh = \"cube\"\nscale = -1.0\n");
        assert!(why.contains("scale"), "{why}");
        assert_eq!(line, Some(3));
        let (_, why) = err("[light]\nkind = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n");
        assert!(why.contains("direction"), "{why}");
        let (line, why) = err("[light]\nposition = [1.0, 2.0, 3.0]\ndirection = [0.0, 0.0, -1.0]\n");
        assert_eq!(line, Some(3), "{why}");
        assert!(
            why.starts_with("light.direction does not apply to a point light"),
            "{why}"
        );
        let (line, why) = err("[light]\nposition = [1.0, 2.0, 3.0]\nkind = \"directional\"\n");
        assert_eq!(line, Some(2), "{why}");
        assert!(
            why.starts_with("light.position does not apply to a directional light"),
            "{why}"
        );
        let text = "[light]\nkind = \"directional\"\n\nattenuation = [1.0, 0.5, 0.0]\n";
        let (line, why) = err(text);
        assert_eq!(line, Some(4), "{why}");
        assert!(
            why.starts_with("light.attenuation does not apply to a directional light"),
            "{why}"
        );
        // A point light reads it; the camera may write both of its views'
        // keys, as DESIGN §7's defaults do.
        let text = "[camera]\nfov_y = 45.0\nheight = 4.0\n[light]\nattenuation = [1.0, 0.5, 0.0]\n";
        assert!(parse(text, Path::new("s.toml")).is_ok());
        let (_, why) = err("[[object]]\nmesh = \"sphere:2x1\"\n");
        assert!(why.contains("sphere"), "{why}");
    }

    /// The line is the offending key's own, not the first line that
    /// writes a key of that name in another table or object.
    #[test]
    fn errors_name_the_line_of_that_key_in_that_table() {
        let two = "[[object]]\nmesh = \"cube\"\nscale = 1.0\n\n[[object]]\nmesh = \"cube\"\nscale = -1.0\n";
        assert_eq!(
            err(two),
            (
                Some(7),
                "object[1].scale must be a finite number ≥ 0, got -1".into()
            )
        );
        let (line, why) = err("[camera]\nposition = [0.0, 0.0, 6.0]\n[light]\nposition = [nan, 0.0, 0.0]\n");
        assert_eq!(line, Some(4), "{why}");
        let colour = "[[object]]\n[object.material]\ncolor = [0.1, 0.2, 0.3]\n[[object]]\n[object.material]\ncolor = [0.1, -0.2, 0.3]\n";
        assert_eq!(err(colour).0, Some(6));
        let (line, why) = err("[[object]]\nmesh = \"cube\"\n[[object]]\nmesh = \"sphere:2x2\"\n");
        assert_eq!(line, Some(4));
        assert!(why.starts_with("object[1].mesh: sphere needs"), "{why}");
        // Inline tables and dotted keys have spans too.
        assert_eq!(
            err("\ncamera = { position = [0.0, 0.0, 6.0], fov_y = -3.0 }\n").0,
            Some(2)
        );
        assert_eq!(err("[[object]]\nmaterial.shininess = -1.0\n").0, Some(2));
        // A default that fails (far under the near written) names the line
        // of the other key its message names, else the table.
        let (line, why) = err("\n[camera]\nnear = 200.0\n");
        assert_eq!(line, Some(3), "{why}");
        let (line, why) = err("[camera]\nfov_y = 40.0\nposition = [0.0, 0.0, 0.0]\n");
        assert_eq!(
            (line, why.as_str()),
            (Some(3), "camera.target: must differ from camera.position")
        );
        let (line, why) =
            err("\n[camera]\nfov_y = 40.0\n[light]\ndirection = [0.0, 0.0, 0.0]\nkind = \"directional\"\n");
        assert!(
            why.starts_with("light.direction") && line == Some(5),
            "{line:?} {why}"
        );
        let (line, why) = err("[camera]\nnear = 0.5\nfar = inf\n");
        assert_eq!((line, why.starts_with("camera.far")), (Some(3), true), "{why}");
        let (line, why) = err("[camera]\nup = [0.0, 0.0, 0.0]\n");
        assert_eq!(
            (line, why.as_str()),
            (Some(2), "camera.up: must not be the zero vector")
        );
        let (line, why) = err("[camera]\nposition = [0.0, 0.0, 3e38]\ntarget = [0.0, 0.0, -3e38]\n");
        assert_eq!(line, Some(3), "{why}");
        assert!(why.contains("overflows"), "{why}");
        let (line, why) = err("[light]\nspecular = [1.0, -1.0, 1.0]\n");
        assert_eq!(
            (line, why.starts_with("light.specular")),
            (Some(2), true),
            "{why}"
        );
    }
}
