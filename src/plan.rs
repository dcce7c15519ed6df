//! The effect plan: what can change a pixel, decided before drawing.
//!
//! Input: the scene, its meshes and the render options. Output: a [`Plan`]
//! — which illumination terms run, whether attenuation, per-sample light
//! and view directions, depth test, clipping and each interpolated
//! attribute are needed — with a reason for each decision. The pipeline
//! picks its code path from the plan, so what the plan turns off is not
//! computed at all (the counters in `pipeline::counters::Counters` prove it).
//!
//! `--explain` prints [`Plan::explain`]; the JSON frame carries
//! [`Plan::flags`].
//!
//! Cost: once per frame, a few comparisons per object and material and a
//! short string per decision; [`Plan::set_near_clip`] after the vertex
//! stage replaces one decision.

use crate::mesh::Mesh;
use crate::scene::{LightKind, Projection, Scene};
use crate::shade::{Shading, Terms};

/// One decision: a stage or term, on or off, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Decision {
    /// The JSON key.
    pub key: &'static str,
    /// On or off.
    pub on: bool,
    /// Why, in a few words.
    pub why: String,
}

/// Which effects the frame simulates.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Terms of the model that run (after `--terms` and the materials).
    pub terms: Terms,
    /// `f_att` varies with distance (point light with c1 or c2 ≠ 0).
    pub attenuation: bool,
    /// `L` is computed per sample (Phong shading with a point light).
    pub per_sample_light_dir: bool,
    /// `V` is computed per sample (Phong, specular, perspective).
    pub per_sample_view_dir: bool,
    /// Normals are interpolated per sample (Phong on a smooth mesh).
    pub interpolate_normals: bool,
    /// World positions are interpolated per sample (needed by L, V or d).
    pub interpolate_world: bool,
    /// Colours are interpolated per sample (Gouraud).
    pub interpolate_color: bool,
    /// A z-buffer is kept and tested.
    pub depth_test: bool,
    /// Some vertex is outside the near/far planes or guard band this frame
    /// (set by the pipeline after the vertex stage).
    pub near_clip: bool,
    /// The decisions with reasons, in display order.
    pub decisions: Vec<Decision>,
}

/// Flags a caller may use to force an effect on that the plan would skip
/// (to measure what skipping saves, and to test it changes no pixel).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Force {
    /// Keep the z-buffer even where the plan proves it unnecessary.
    pub depth_test: bool,
    /// Interpolate world positions and compute L and V per sample.
    pub per_sample_geometry: bool,
    /// Evaluate attenuation per sample even when it is constant.
    pub attenuation: bool,
    /// Evaluate every requested term even where all coefficients (or the
    /// light's intensity) are zero.
    pub zero_terms: bool,
}

impl Plan {
    /// Decide the plan for a scene drawn with `shading` and `terms`.
    #[must_use]
    pub fn new(scene: &Scene, meshes: &[Mesh], shading: Shading, terms: Terms, force: Force) -> Plan {
        let mut d = Vec::new();
        let mut say = |key, on, why: String| d.push(Decision { key, on, why });
        let lit = shading != Shading::Wireframe;
        let no_objects = meshes.is_empty();
        let mats = || scene.objects.iter().map(|o| &o.material);
        let all_zero = |v: [f32; 3]| v.iter().all(|&x| x == 0.0);

        let term = |on_flag: bool, name: &str, zero: bool, light_zero: bool| -> (bool, String) {
            let k = match name {
                "ambient" => "ka",
                "diffuse" => "kd",
                _ => "ks",
            };
            if !lit {
                (false, "wireframe: no lighting".into())
            } else if !on_flag {
                (false, format!("--terms leaves {name} out"))
            } else if no_objects {
                (false, "the scene has no objects".into())
            } else if zero && !force.zero_terms {
                (false, format!("every material has {k} = 0"))
            } else if light_zero && !force.zero_terms {
                (false, format!("the light's {name} intensity is 0"))
            } else if zero {
                (true, format!("forced on (every material has {k} = 0)"))
            } else if light_zero {
                (true, format!("forced on (the light's {name} intensity is 0)"))
            } else {
                (true, format!("a material has {k} > 0"))
            }
        };
        let l = &scene.light;
        let (ambient, why) = term(
            terms.ambient,
            "ambient",
            mats().all(|m| all_zero(m.ambient)),
            all_zero(l.ambient),
        );
        say("ambient", ambient, why);
        let (diffuse, why) = term(
            terms.diffuse,
            "diffuse",
            mats().all(|m| all_zero(m.diffuse)),
            all_zero(l.diffuse),
        );
        say("diffuse", diffuse, why);
        let (specular, why) = term(
            terms.specular,
            "specular",
            mats().all(|m| all_zero(m.specular)),
            all_zero(l.specular),
        );
        say("specular", specular, why);
        let direct = diffuse || specular;

        let point = l.kind == LightKind::Point;
        let varying = l.attenuation[1] != 0.0 || l.attenuation[2] != 0.0;
        let attenuation = direct && point && (varying || force.attenuation);
        say(
            "attenuation",
            attenuation,
            if !direct {
                "no diffuse or specular term to attenuate".into()
            } else if !point {
                "directional light: f_att = 1".into()
            } else if !varying && !force.attenuation {
                "c1 = c2 = 0: f_att = min(1, 1/c0) is constant".into()
            } else if !varying {
                "forced on (c1 = c2 = 0: f_att is constant)".into()
            } else {
                "point light, f_att varies with distance".into()
            },
        );

        let phong = shading == Shading::Phong;
        let per_sample_light_dir = phong && direct && (point || force.per_sample_geometry);
        say(
            "per_sample_light_dir",
            per_sample_light_dir,
            if !phong {
                unlit_reason(shading)
            } else if !direct {
                "no diffuse or specular term".into()
            } else if !point && !force.per_sample_geometry {
                "directional light: L is constant".into()
            } else if !point {
                "forced on (directional light: L is constant)".into()
            } else {
                "point light: L varies across a surface".into()
            },
        );
        let perspective = scene.camera.projection == Projection::Perspective;
        let per_sample_view_dir = phong && specular && (perspective || force.per_sample_geometry);
        say(
            "per_sample_view_dir",
            per_sample_view_dir,
            if !phong {
                unlit_reason(shading)
            } else if !specular {
                "no specular term: V is not used".into()
            } else if !perspective && !force.per_sample_geometry {
                "orthographic camera: V is constant".into()
            } else if !perspective {
                "forced on (orthographic camera: V is constant)".into()
            } else {
                "perspective camera: V varies across a surface".into()
            },
        );
        let smooth = meshes.iter().any(|m| m.smooth);
        let interpolate_normals = phong && direct && smooth;
        say(
            "interpolate_normals",
            interpolate_normals,
            if !phong {
                "only Phong shading interpolates normals".into()
            } else if !direct {
                "no diffuse or specular term: normals are not needed".into()
            } else if !smooth {
                "no smooth mesh: the face normal is constant per triangle".into()
            } else {
                "smooth mesh under Phong shading".into()
            },
        );
        let interpolate_world = per_sample_light_dir || per_sample_view_dir || (phong && attenuation);
        say(
            "interpolate_world",
            interpolate_world,
            if interpolate_world && !point && !perspective {
                "forced on (L and V are constant)".into()
            } else if interpolate_world {
                "L, V or the light distance vary per sample".into()
            } else {
                "no per-sample L, V or distance".into()
            },
        );
        let interpolate_color = shading == Shading::Gouraud;
        say(
            "interpolate_color",
            interpolate_color,
            if interpolate_color {
                "Gouraud interpolates vertex colours".into()
            } else {
                format!("{} shading has no vertex colours", shading.name())
            },
        );
        let single_convex = meshes.len() == 1 && meshes[0].convex;
        let depth_test = lit && !no_objects && (!single_convex || force.depth_test);
        say(
            "depth_test",
            depth_test,
            if no_objects {
                "the scene has no objects".into()
            } else if !lit {
                "wireframe: edges are drawn without depth".into()
            } else if single_convex && !force.depth_test {
                "one convex mesh, back faces culled: visible faces never overlap".into()
            } else if single_convex {
                "forced on (one convex mesh: visible faces never overlap)".into()
            } else {
                "several meshes or a non-convex one".into()
            },
        );
        Plan {
            terms: Terms {
                ambient,
                diffuse,
                specular,
            },
            attenuation,
            per_sample_light_dir,
            per_sample_view_dir,
            interpolate_normals,
            interpolate_world,
            interpolate_color,
            depth_test,
            near_clip: false,
            decisions: d,
        }
    }

    /// The plan of a frame without a 3D pass (the 2D figures): every
    /// effect off, with the keys DESIGN §6 lists, so a reader of the JSON
    /// finds `plan.depth_test` in every frame.
    #[must_use]
    pub fn none() -> Plan {
        let empty = Scene {
            objects: Vec::new(),
            ..Scene::default()
        };
        let mut p = Plan::new(
            &empty,
            &[],
            Shading::Wireframe,
            Terms::default(),
            Force::default(),
        );
        p.set_near_clip(false);
        for d in &mut p.decisions {
            d.on = false;
            d.why = "a 2D figure: no 3D pipeline".into();
        }
        p.depth_test = false;
        p
    }

    /// Record whether this frame needed clipping.
    pub fn set_near_clip(&mut self, needed: bool) {
        self.near_clip = needed;
        self.decisions.retain(|d| d.key != "near_clip");
        self.decisions.push(Decision {
            key: "near_clip",
            on: needed,
            why: if needed {
                "a vertex is outside the near or far plane or the guard band".into()
            } else {
                "every vertex is inside the near and far planes and the guard band".into()
            },
        });
    }

    /// The plan as `key: on|off — why` lines.
    #[must_use]
    pub fn explain(&self) -> String {
        let mut s = String::from("effect plan:\n");
        for d in &self.decisions {
            let state = if d.on { "on " } else { "off" };
            s.push_str(&format!("  {:<22} {state} — {}\n", format!("{}:", d.key), d.why));
        }
        s
    }

    /// The decisions as `(key, on)` pairs, for the JSON frame.
    #[must_use]
    pub fn flags(&self) -> Vec<(&'static str, bool)> {
        self.decisions.iter().map(|d| (d.key, d.on)).collect()
    }
}

/// Why a shading other than Phong computes nothing per sample.
fn unlit_reason(shading: Shading) -> String {
    match shading {
        Shading::Wireframe => "wireframe shading evaluates no light".into(),
        s => format!("{} shading evaluates light per triangle or vertex", s.name()),
    }
}
