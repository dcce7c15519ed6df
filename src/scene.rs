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
    #[serde(rename = "object")]
    pub objects: Vec<Object>,
    /// Directory that relative OBJ paths are resolved against.
    #[serde(skip)]
    pub base_dir: PathBuf,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            camera: Camera::default(),
            light: Light::default(),
            objects: vec![Object::default()],
            base_dir: PathBuf::new(),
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
                    let why = match e {
                        crate::cli::DimsError::TooLarge => crate::cli::too_large(d),
                        crate::cli::DimsError::Malformed => {
                            format!("expected {name}:AxB with whole numbers ≥ 1, got {s:?}")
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

impl MeshSpec {}

impl Scene {
    /// Load every object's mesh, applying its `smooth` setting.
    pub fn load_meshes(&self) -> Result<Vec<Mesh>, Error> {
        self.objects
            .iter()
            .map(|o| {
                let mut m = MeshSpec::parse(&o.mesh)?.load(&self.base_dir)?;
                match o.smooth {
                    Some(true) if !m.smooth => m.average_normals(),
                    Some(false) => m.smooth = false,
                    _ => {}
                }
                Ok(m)
            })
            .collect()
    }
}
