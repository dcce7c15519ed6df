//! Scene files: TOML text → [`Scene`], with errors that name the line.
//!
//! Input: a path or TOML text. Output: a validated [`Scene`]. Syntax,
//! unknown keys, wrong types and vectors of the wrong length are reported
//! while parsing, with the line of the offending value; values that parse
//! but make no sense (a negative scale, NaN, a zero directional light) are reported
//! here with their key.

use std::path::Path;

use super::{LightKind, Scene};
use crate::error::Error;

/// Read and parse a scene file.
pub fn load(path: &Path) -> Result<Scene, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Input {
        path: path.to_path_buf(),
        line: None,
        why: format!("cannot read scene: {e}"),
    })?;
    let mut scene = parse(&text, path)?;
    scene.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Ok(scene)
}

/// Parse scene text; `path` names it in errors.
pub fn parse(text: &str, path: &Path) -> Result<Scene, Error> {
    let mut scene: Scene = toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
        Error::Input {
            path: path.to_path_buf(),
            line,
            why: e.message().trim().to_string(),
        }
    })?;
    if scene.objects.is_empty() {
        scene.objects = Scene::default().objects;
    }
    validate(&scene).map_err(|why| Error::Input {
        path: path.to_path_buf(),
        line: find_key_line(text, &why),
        why,
    })?;
    Ok(scene)
}

/// The line of the first `key =` named at the start of a message.
fn find_key_line(text: &str, why: &str) -> Option<usize> {
    let key = why
        .split_whitespace()
        .next()?
        .trim_end_matches(':')
        .rsplit('.')
        .next()?;
    let key = key.split(['[', '/']).next()?;
    text.lines()
        .position(|l| {
            l.trim_start()
                .strip_prefix(key)
                .is_some_and(|r| r.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}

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
            return Err(format!("{k} must be finite, got {v:?}"));
        }
    }
    if l.ambient
        .iter()
        .chain(&l.diffuse)
        .chain(&l.specular)
        .any(|&x| x < 0.0)
    {
        return Err("light intensities must not be negative".into());
    }
    if l.attenuation.iter().any(|&c| c < 0.0) || l.attenuation.iter().all(|&c| c == 0.0) {
        return Err(format!(
            "light.attenuation needs c0, c1, c2 ≥ 0 and not all zero, got {:?}",
            l.attenuation
        ));
    }
    if l.kind == LightKind::Directional && l.direction.iter().all(|&x| x == 0.0) {
        return Err("light.direction of a directional light must not be zero".into());
    }
    for (i, o) in s.objects.iter().enumerate() {
        let at = |k: &str| format!("object[{i}].{k}");
        for (k, v) in [
            ("position", o.position),
            ("rotation", o.rotation),
            ("spin", o.spin),
        ] {
            if !finite(&v) {
                return Err(format!("{} must be finite, got {v:?}", at(k)));
            }
        }
        if !(o.scale.is_finite() && o.scale >= 0.0) {
            return Err(format!(
                "{} must be a finite number ≥ 0, got {}",
                at("scale"),
                o.scale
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
                    "{} must be finite and ≥ 0, got {v:?}",
                    at(&format!("material.{k}"))
                ));
            }
        }
        if !(m.shininess.is_finite() && m.shininess >= 0.0) {
            return Err(format!(
                "{} must be finite and ≥ 0, got {}",
                at("material.shininess"),
                m.shininess
            ));
        }
        super::MeshSpec::parse(&o.mesh).map_err(|e| format!("{} {e}", at("mesh")))?;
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

    #[test]
    fn errors_name_the_line() {
        assert_eq!(err("[camera]\nfov_y = 45.0\nbogus = 1\n").0, Some(3));
        let (line, why) = err("[camera]\nposition = [1.0, 2.0]\n");
        assert_eq!(line, Some(2));
        assert!(why.contains("3 numbers"), "{why}");
        assert_eq!(err("[camera]\nfov_y = \"wide\"\n").0, Some(2));
        assert_eq!(err("[camera\n").0, Some(1));
        let (line, why) = err("[camera]\nnear = 1.0\nfar = 0.5\n");
        assert!(why.contains("near"), "{why}");
        assert_eq!(line, Some(2));
        let (line, why) = err("[[object]]\nmesh = \"cube\"\nscale = -1.0\n");
        assert!(why.contains("scale"), "{why}");
        assert_eq!(line, Some(3));
        let (_, why) = err("[light]\nkind = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n");
        assert!(why.contains("direction"), "{why}");
        let (_, why) = err("[[object]]\nmesh = \"sphere:2x1\"\n");
        assert!(why.contains("sphere"), "{why}");
    }
}
