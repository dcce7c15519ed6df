//! The scene: camera, light, objects and their materials (DESIGN §7).
//!
//! Input: a TOML file ([`load`]) or the built-in default (the classic
//! cube). Output: a [`Scene`] value, plus the [`Mesh`]es its objects name,
//! loaded once ([`Scene::load_meshes`]). Every field has a default; unknown
//! keys are errors.

pub mod load;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Deserializer};

/// Deserialize exactly three numbers: serde's fixed-size arrays accept a
/// longer TOML array silently, which would hide a typo.
fn vec3<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 3], D::Error> {
    let v = Vec::<f32>::deserialize(d)?;
    <[f32; 3]>::try_from(v.as_slice())
        .map_err(|_| serde::de::Error::custom(format!("expected an array of 3 numbers, got {}", v.len())))
}

use crate::error::Error;
use crate::mesh::{Mesh, builtin, obj};

/// The objects, refused at the first past [`MAX_OBJECTS`] while they are
/// read, so a scene file of millions of `{}` never becomes millions of
/// [`Object`]s. The message names that object, so that the loader can
/// give its line.
fn capped_objects<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Object>, D::Error> {
    struct Capped;
    impl<'de> serde::de::Visitor<'de> for Capped {
        type Value = Vec<Object>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("an array of objects")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<Object>, A::Error> {
            let mut objects = Vec::new();
            while let Some(o) = seq.next_element::<Object>()? {
                if objects.len() == MAX_OBJECTS {
                    return Err(serde::de::Error::custom(too_many_objects(MAX_OBJECTS)));
                }
                objects.push(o);
            }
            Ok(objects)
        }
    }
    d.deserialize_seq(Capped)
}

/// The refusal of object `i`, the first past [`MAX_OBJECTS`].
pub(crate) fn too_many_objects(i: usize) -> String {
    format!("object[{i}]: a scene may have at most {MAX_OBJECTS} objects")
}

/// A whole scene.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The one light.
    pub light: Light,
    /// The objects (`[[object]]`); a file without any gets the classic cube,
    /// one with `object = []` none.
    #[serde(rename = "object", deserialize_with = "capped_objects")]
    pub objects: Vec<Object>,
    /// Directory that relative OBJ paths are resolved against.
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// The file the scene was read from, for errors found while its
    /// meshes load ([`Scene::load_meshes`]); `None` for a scene built in
    /// code.
    #[serde(skip)]
    pub origin: Origin,
}

/// Where a scene was read from: its file and text, and the objects and
/// base directory it had then. A mesh that fails to load is reported at
/// its object's line in that file only while the scene still has those
/// objects and that directory — not once `--mesh` has replaced them.
#[derive(Clone, Debug, Default)]
pub struct Origin(pub(crate) Option<Read>);

/// A scene file as read ([`Origin`]).
#[derive(Clone, Debug)]
pub(crate) struct Read {
    /// The scene file, as named.
    pub(crate) path: PathBuf,
    /// Its text, to find an object's line in (shared, not copied).
    pub(crate) text: std::sync::Arc<str>,
    /// Each object's `mesh` as read.
    pub(crate) meshes: Vec<String>,
    /// The base directory as read.
    pub(crate) base_dir: PathBuf,
}

/// Where a scene came from is not part of its value: two scenes that
/// describe the same thing are equal wherever each was read (or built).
impl PartialEq for Origin {
    fn eq(&self, _: &Origin) -> bool {
        true
    }
}

/// The most objects a scene may have: each object costs its mesh's fixed
/// overhead (about 2 KB for a cube, whatever its triangles) and its own
/// setup per frame, so the total triangle cap alone would still let a
/// 16 MiB scene of bare `[[object]]` lines ask for gigabytes.
pub const MAX_OBJECTS: usize = 1 << 16;

/// The most triangles the meshes of one scene may have together: the cap
/// of one mesh ([`crate::mesh::MAX_TRIANGLES`]), so a scene needs at most
/// the memory its largest allowed mesh would.
pub const MAX_SCENE_TRIANGLES: usize = crate::mesh::MAX_TRIANGLES;

impl Default for Scene {
    fn default() -> Self {
        Scene {
            camera: Camera::default(),
            light: Light::default(),
            objects: vec![Object::default()],
            base_dir: PathBuf::new(),
            origin: Origin::default(),
        }
    }
}

/// Perspective or orthographic.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// Vanishing lines; eye at `position`.
    #[default]
    Perspective,
    /// Parallel lines; eye at infinity along `target − position`.
    Orthographic,
}

/// `[camera]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Camera {
    /// `perspective` or `orthographic`.
    pub projection: Projection,
    /// Eye position.
    #[serde(deserialize_with = "vec3")]
    pub position: [f32; 3],
    /// Point looked at.
    #[serde(deserialize_with = "vec3")]
    pub target: [f32; 3],
    /// Up direction (need not be exactly perpendicular).
    #[serde(deserialize_with = "vec3")]
    pub up: [f32; 3],
    /// Vertical field of view, degrees (perspective).
    pub fov_y: f32,
    /// World units across the rows (orthographic).
    pub height: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            projection: Projection::Perspective,
            position: [0.0, 0.0, 6.0],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov_y: 45.0,
            height: 4.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

/// Point or directional light.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LightKind {
    /// At `position`, attenuated with distance.
    #[default]
    Point,
    /// Travelling along `direction`, no attenuation.
    Directional,
}

/// `[light]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Light {
    /// `point` or `directional`.
    pub kind: LightKind,
    /// Position of a point light.
    #[serde(deserialize_with = "vec3")]
    pub position: [f32; 3],
    /// The way a directional light travels (`L = −direction`).
    #[serde(deserialize_with = "vec3")]
    pub direction: [f32; 3],
    /// `Ia`.
    #[serde(deserialize_with = "vec3")]
    pub ambient: [f32; 3],
    /// `Id`.
    #[serde(deserialize_with = "vec3")]
    pub diffuse: [f32; 3],
    /// `Is`.
    #[serde(deserialize_with = "vec3")]
    pub specular: [f32; 3],
    /// `c0, c1, c2` of `f_att = min(1, 1 / (c0 + c1·d + c2·d²))`.
    #[serde(deserialize_with = "vec3")]
    pub attenuation: [f32; 3],
}

impl Default for Light {
    fn default() -> Self {
        Light {
            kind: LightKind::Point,
            position: [4.0, 5.0, 6.0],
            direction: [-1.0, -1.0, -1.0],
            ambient: [1.0; 3],
            diffuse: [1.0; 3],
            specular: [1.0; 3],
            attenuation: [1.0, 0.0, 0.0],
        }
    }
}

/// `[[object]]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Object {
    /// `cube`, `sphere[:SxT]`, `torus[:MxN]` or a path to an `.obj`.
    pub mesh: String,
    /// World position.
    #[serde(deserialize_with = "vec3")]
    pub position: [f32; 3],
    /// Degrees about X, then Y, then Z.
    #[serde(deserialize_with = "vec3")]
    pub rotation: [f32; 3],
    /// Uniform scale.
    pub scale: f32,
    /// Average face normals into vertex normals. Unset: the mesh decides
    /// (sphere, torus and OBJ files with `vn` are smooth, the cube is not).
    pub smooth: Option<bool>,
    /// Degrees per second about X, Y, Z, for animation.
    #[serde(deserialize_with = "vec3")]
    pub spin: [f32; 3],
    /// The surface.
    pub material: Material,
}

impl Default for Object {
    fn default() -> Self {
        Object {
            mesh: "cube".into(),
            position: [0.0; 3],
            rotation: [0.0; 3],
            scale: 1.0,
            smooth: None,
            spin: [0.0, 40.0, 0.0],
            material: Material::default(),
        }
    }
}

/// `[object.material]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Surface colour `c`.
    #[serde(deserialize_with = "vec3")]
    pub color: [f32; 3],
    /// `ka`.
    #[serde(deserialize_with = "vec3")]
    pub ambient: [f32; 3],
    /// `kd`.
    #[serde(deserialize_with = "vec3")]
    pub diffuse: [f32; 3],
    /// `ks`.
    #[serde(deserialize_with = "vec3")]
    pub specular: [f32; 3],
    /// `α`.
    pub shininess: f32,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            color: [0.25, 0.5, 1.0],
            ambient: [0.15; 3],
            diffuse: [0.8; 3],
            specular: [0.5; 3],
            shininess: 32.0,
        }
    }
}

/// A parsed `mesh = "…"` value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MeshSpec {
    /// The classic cube.
    Cube,
    /// UV sphere, slices × stacks.
    Sphere(u32, u32),
    /// Torus, major × minor segments.
    Torus(u32, u32),
    /// A Wavefront OBJ file.
    Obj(PathBuf),
}

impl MeshSpec {
    /// Parse `cube`, `sphere[:SxT]`, `torus[:MxN]`, or anything else as a
    /// path.
    pub fn parse(s: &str) -> Result<Self, Error> {
        let (name, dims) = match s.split_once(':') {
            Some((n, d)) if matches!(n, "sphere" | "torus") => (n, Some(d)),
            _ => (s, None),
        };
        let dims = |default: (u32, u32)| -> Result<(u32, u32), Error> {
            match dims {
                None => Ok(default),
                Some(d) => crate::cli::parse_dims(d).map_err(|e| {
                    // Whole numbers under the minimum (`sphere:0x0`) get
                    // the minimum's message, as `sphere:1x1` does.
                    let whole = d
                        .split_once('x')
                        .and_then(|(a, b)| Some((a.parse().ok()?, b.parse().ok()?)));
                    if let Some((a, b)) = whole
                        && let Err(e) = builtin::check(name == "torus", a, b)
                    {
                        return e;
                    }
                    let why = match e {
                        crate::cli::DimsError::TooLarge => crate::cli::too_large(d),
                        crate::cli::DimsError::Malformed => {
                            let (least, like) = match name {
                                "torus" => ("3x3", "torus:64x32"),
                                _ => ("3x2", "sphere:48x24"),
                            };
                            format!("expected {name}:AxB, at least {least}, like {like}, got {s:?}")
                        }
                    };
                    Error::invalid("mesh", why)
                }),
            }
        };
        Ok(match name {
            "cube" => MeshSpec::Cube,
            "sphere" => {
                let (a, b) = dims((48, 24))?;
                builtin::check(false, a, b)?;
                MeshSpec::Sphere(a, b)
            }
            "torus" => {
                let (a, b) = dims((64, 32))?;
                builtin::check(true, a, b)?;
                MeshSpec::Torus(a, b)
            }
            "" => return Err(Error::invalid("mesh", "empty mesh name")),
            path => MeshSpec::Obj(PathBuf::from(path)),
        })
    }

    /// The triangles a built-in mesh will have (known before it is
    /// built); `None` for an OBJ file, counted as it is parsed.
    #[must_use]
    pub fn triangles(&self) -> Option<u64> {
        match *self {
            MeshSpec::Cube => Some(12),
            MeshSpec::Sphere(a, b) => Some(builtin::triangles(false, a, b)),
            MeshSpec::Torus(a, b) => Some(builtin::triangles(true, a, b)),
            MeshSpec::Obj(_) => None,
        }
    }

    /// Build or load the mesh; relative OBJ paths resolve against `base`.
    pub fn load(&self, base: &Path) -> Result<Mesh, Error> {
        match self {
            MeshSpec::Cube => Ok(builtin::cube()),
            MeshSpec::Sphere(a, b) => builtin::sphere(*a, *b),
            MeshSpec::Torus(a, b) => builtin::torus(*a, *b),
            MeshSpec::Obj(p) => match self.missing(base) {
                // Most likely meant as a built-in name: say which there are.
                Some(m) if m.bare => Err(Error::Input {
                    path: m.full,
                    line: None,
                    why: format!("no such file, and not a built-in mesh {}", load::BUILT_IN),
                }),
                _ => obj::load(&base.join(p)),
            },
        }
    }

    /// For an OBJ path (under `base`) that names no file: where it was
    /// looked for, and whether it is a bare word (`CUBE`, `cone`: no
    /// extension, no directory), which was most likely meant as a built-in
    /// mesh's name. `None` for a built-in, or a file that is there (or
    /// unreadable for another reason, which loading reports).
    pub(crate) fn missing(&self, base: &Path) -> Option<Missing> {
        let MeshSpec::Obj(p) = self else { return None };
        let full = base.join(p);
        let gone = std::fs::metadata(&full).is_err_and(|e| e.kind() == std::io::ErrorKind::NotFound);
        gone.then(|| Missing {
            bare: p.extension().is_none() && p.components().count() == 1,
            full,
        })
    }
}

/// An OBJ path that names no file ([`MeshSpec::missing`]).
pub(crate) struct Missing {
    /// The path it was looked for at.
    pub full: PathBuf,
    /// A bare word, likely meant as a built-in name.
    pub bare: bool,
}

impl Scene {
    /// The OBJ files the objects name, resolved against the base
    /// directory as [`Scene::load_meshes`] resolves them.
    #[must_use]
    pub fn obj_paths(&self) -> Vec<PathBuf> {
        let specs = self.objects.iter().map(|o| MeshSpec::parse(&o.mesh));
        specs
            .filter_map(|spec| match spec {
                Ok(MeshSpec::Obj(p)) => Some(self.base_dir.join(p)),
                _ => None,
            })
            .collect()
    }

    /// Load every object's mesh, applying its `smooth` setting. At most
    /// [`MAX_OBJECTS`] objects and [`MAX_SCENE_TRIANGLES`] triangles in
    /// all: the built-ins' counts are known before anything is built (and
    /// are reserved first), and an OBJ file is parsed with what the
    /// others leave as its cap, so no mesh is built past the cap. A refusal names the object that
    /// crosses it, at its line in the scene file where it has one.
    pub fn load_meshes(&self) -> Result<Vec<Mesh>, Error> {
        let specs = self
            .objects
            .iter()
            .map(|o| MeshSpec::parse(&o.mesh))
            .collect::<Result<Vec<_>, _>>()?;
        check_totals(specs.iter().map(MeshSpec::triangles)).map_err(|why| self.scene_error(why))?;
        // The built-ins' triangles are reserved first, so an OBJ file
        // before them cannot take what they need.
        let builtin: u64 = specs.iter().filter_map(MeshSpec::triangles).sum();
        let mut total = usize::try_from(builtin).unwrap_or(MAX_SCENE_TRIANGLES);
        let mut meshes = Vec::with_capacity(specs.len());
        for (i, (o, spec)) in self.objects.iter().zip(&specs).enumerate() {
            let left = MAX_SCENE_TRIANGLES.saturating_sub(total);
            let mut m = match spec {
                // Parsed with what the others leave as its cap; any
                // refusal is also the scene's, at this object's line, with
                // the path that was tried.
                MeshSpec::Obj(p) => {
                    // The path tried, absolute in the scene's errors (its
                    // base directory may be relative); a `--mesh` path as
                    // it was given.
                    let full = self.base_dir.join(p);
                    let full = match self.read_from() {
                        Some(_) => std::path::absolute(&full).unwrap_or(full),
                        None => full,
                    };
                    let note = match left < crate::mesh::MAX_TRIANGLES {
                        true => {
                            format!(", what the scene's other objects leave of its {MAX_SCENE_TRIANGLES}")
                        }
                        false => String::new(),
                    };
                    let loaded = match spec.missing(&self.base_dir) {
                        Some(_) => spec.load(&self.base_dir),
                        None => obj::load_limited(&full, left.min(crate::mesh::MAX_TRIANGLES), &note),
                    };
                    let m = loaded.map_err(|e| {
                        let text = e.to_string();
                        let why = match !note.is_empty() && text.ends_with(&note) {
                            true => format!(
                                "the scene's meshes would have more than {MAX_SCENE_TRIANGLES} \
                                 triangles, the limit for a scene: {text}"
                            ),
                            false => text,
                        };
                        self.object_failure(i, why, e)
                    })?;
                    total += m.len();
                    m
                }
                spec => spec.load(&self.base_dir)?,
            };
            match o.smooth {
                Some(true) if !m.smooth => m.average_normals(),
                Some(false) => m.smooth = false,
                _ => {}
            }
            meshes.push(m);
        }
        Ok(meshes)
    }

    /// An error about the objects, `why` naming one first (`object[i]…`):
    /// at its line in the scene file while the scene is the one read from
    /// it, else the bare message.
    pub(crate) fn scene_error(&self, why: String) -> Error {
        match self.read_from() {
            Some(o) => Error::Input {
                path: o.path.clone(),
                line: load::key_line(&o.text, &why),
                why,
            },
            None => Error::invalid("scene", why),
        }
    }

    /// `e`, a failure to load object `i`'s mesh, as the scene's error
    /// (`why` at the object's line) while the scene is the one read from
    /// its file; else `e` itself (a `--mesh` path names itself).
    fn object_failure(&self, i: usize, why: String, e: Error) -> Error {
        match self.read_from() {
            Some(_) => self.scene_error(format!("object[{i}].mesh: {why}")),
            None => e,
        }
    }

    /// The file the scene was read from, while the scene still has the
    /// objects and base directory it was read with (`--mesh` replaces
    /// both).
    fn read_from(&self) -> Option<&Read> {
        self.origin.0.as_ref().filter(|o| {
            o.base_dir == self.base_dir
                && o.meshes.len() == self.objects.len()
                && o.meshes.iter().zip(&self.objects).all(|(m, obj)| *m == obj.mesh)
        })
    }
}

/// Check the object count and the built-in meshes' triangles against the
/// scene's caps; an OBJ (`None`) counts nothing yet. On failure, why,
/// naming the object that crosses a cap first (`object[i]…`).
pub(crate) fn check_totals(triangles: impl Iterator<Item = Option<u64>>) -> Result<(), String> {
    let mut total = 0u64;
    for (i, t) in triangles.enumerate() {
        if i >= MAX_OBJECTS {
            return Err(too_many_objects(i));
        }
        total = total.saturating_add(t.unwrap_or(0));
        if total > MAX_SCENE_TRIANGLES as u64 {
            return Err(format!(
                "object[{i}].mesh: with this object the scene's meshes would have {total} \
                 triangles; the limit for a scene is {MAX_SCENE_TRIANGLES}"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Segment counts below a mesh's minimum say the minimum, whether they
    /// are zero or merely small; what is not a count says the form.
    #[test]
    fn mesh_names_say_what_is_wrong() {
        let why = |s: &str| MeshSpec::parse(s).unwrap_err().to_string();
        assert_eq!(why("sphere:0x0"), why("sphere:1x1").replace("1x1", "0x0"));
        assert!(
            why("sphere:0x0").contains("at least 3x2"),
            "{}",
            why("sphere:0x0")
        );
        assert!(why("torus:0x5").contains("at least 3x3"));
        assert!(why("sphere:ax2").contains("expected sphere:AxB, at least 3x2"));
        assert!(why("torus:-1x5").contains("expected torus:AxB, at least 3x3"));
        assert!(why("sphere:99999999999x2").contains("too large"));
        assert_eq!(MeshSpec::parse("sphere:3x2").unwrap(), MeshSpec::Sphere(3, 2));
    }
}
