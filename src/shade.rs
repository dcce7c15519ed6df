//! The Phong illumination model, and the names of the shading modes
//! ([`Shading`]: flat, Gouraud and Phong are drawn by `pipeline::shading`
//! and the shaders of `pipeline::fragment`, which evaluate this model).
//!
//! Input: a unit normal `N`, unit vectors to the light `L` and to the eye
//! `V`, the attenuation factor, and a [`Lighting`] of per-object constants.
//! Output: a colour in [0, 1]³. Per RGB channel (`⊗` component-wise):
//!
//! `I = c ⊗ ( Ia⊗ka + f_att · ( Id⊗kd · max(N·L, 0) + Is⊗ks · max(R·V, 0)^α ) )`
//!
//! with `R = 2(N·L)N − L`, the specular term 0 where `N·L ≤ 0`, and
//! `f_att = min(1, 1 / (c0 + c1·d + c2·d²))`, `d` the distance from a point
//! light to the shaded point (a directional light has `f_att = 1`). The
//! surface colour `c` multiplies every term, the ambient one too: an
//! object's ambient light has its colour. [`illuminate`] is generic
//! over which terms are on, so a plan that turns a term off compiles to a
//! path without it (nothing computed and then thrown away). A whole
//! shininess from 1 to 256 is raised by squaring (within 2e-5 of `powf`),
//! and the specular term is skipped where `max(R·V, 0)^α` is below 1e-6
//! (`Lighting::specular_cut`).
//!
//! The modes ([`Shading`]) decide *where* the model is evaluated: once per
//! triangle (flat), per vertex (Gouraud), per sample (Phong).
//!
//! Cost: [`Lighting::new`] once per object; an evaluation a few dot
//! products and multiply-adds for the terms compiled in, plus the power
//! only where `R·V` reaches the cut (by squaring, at most 16
//! multiplications, or `powf`).

use glam::{Vec3, Vec3A};

use crate::scene::{Light, Material};

/// Where illumination is evaluated (`--shading`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Shading {
    /// Edges only, no lighting.
    Wireframe,
    /// Once per triangle, at its centroid, with the face normal.
    Flat,
    /// At the vertices; colours interpolated.
    Gouraud,
    /// Normals interpolated and renormalised; evaluated per sample.
    #[default]
    Phong,
}

impl Shading {
    /// Every mode, in declaration order.
    pub const ALL: [Shading; 4] = [
        Shading::Wireframe,
        Shading::Flat,
        Shading::Gouraud,
        Shading::Phong,
    ];

    /// The CLI name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Shading::Wireframe => "wireframe",
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
    }
}

/// Which terms of the model are switched on (`--terms`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Terms {
    /// `Ia⊗ka`.
    pub ambient: bool,
    /// `Id⊗kd·max(N·L, 0)`.
    pub diffuse: bool,
    /// `Is⊗ks·max(R·V, 0)^α`.
    pub specular: bool,
}

impl Default for Terms {
    fn default() -> Self {
        Terms {
            ambient: true,
            diffuse: true,
            specular: true,
        }
    }
}

impl Terms {
    /// Parse `ambient,diffuse,specular` (any subset, any order; `none`
    /// for no terms).
    pub fn parse(s: &str) -> Result<Terms, String> {
        let mut t = Terms {
            ambient: false,
            diffuse: false,
            specular: false,
        };
        if s.trim() == "none" {
            return Ok(t);
        }
        for w in s.split(',').map(str::trim) {
            match w {
                "ambient" | "a" => t.ambient = true,
                "diffuse" | "d" => t.diffuse = true,
                "specular" | "s" => t.specular = true,
                _ => {
                    return Err(format!(
                        "expected a comma-separated subset of ambient,diffuse,specular (or none), got {w:?}"
                    ));
                }
            }
        }
        Ok(t)
    }

    /// `ambient,diffuse,specular` form.
    #[must_use]
    pub fn label(self) -> String {
        let mut v = Vec::new();
        if self.ambient {
            v.push("ambient");
        }
        if self.diffuse {
            v.push("diffuse");
        }
        if self.specular {
            v.push("specular");
        }
        if v.is_empty() { "none".into() } else { v.join(",") }
    }
}

/// Per-object constants of the model, with switched-off terms zeroed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// `c`.
    pub color: Vec3,
    /// `Ia⊗ka` (zero when ambient is off).
    pub ambient: Vec3,
    /// `Id⊗kd`.
    pub diffuse: Vec3,
    /// `Is⊗ks`.
    pub specular: Vec3,
    /// `α`.
    pub shininess: f32,
    /// `c0, c1, c2`.
    pub attenuation: Vec3,
    /// Below this `R·V`, `(R·V)^α < 1e-6`: the specular term is skipped,
    /// for not calling `powf` on most of a surface. The error per channel
    /// is under `c·Is·ks·10⁻⁶` (`f_att ≤ 1`, and the final clamp only
    /// shrinks it): under a millionth where `c·Is·ks ≤ 1`, and below one
    /// 8-bit step (1/255) while `c·Is·ks < 3900` — colours, intensities
    /// and coefficients above 1 are allowed, so the bound scales with
    /// them.
    pub specular_cut: f32,
    /// `α` when it is a whole number from 1 to 256: the power is then
    /// taken by squaring (at most 16 multiplications, for `α = 255`: eight
    /// squarings and eight products, the last squaring unused; within 2e-5
    /// relative) instead of `powf`; 0 otherwise.
    pub shininess_int: u32,
}

impl Lighting {
    /// Combine a light and a material under the given terms.
    #[must_use]
    pub fn new(light: &Light, m: &Material, terms: Terms) -> Self {
        let on = |b: bool, v: Vec3| if b { v } else { Vec3::ZERO };
        Lighting {
            color: Vec3::from(m.color),
            ambient: on(terms.ambient, Vec3::from(light.ambient) * Vec3::from(m.ambient)),
            diffuse: on(terms.diffuse, Vec3::from(light.diffuse) * Vec3::from(m.diffuse)),
            specular: on(
                terms.specular,
                Vec3::from(light.specular) * Vec3::from(m.specular),
            ),
            shininess: m.shininess,
            attenuation: Vec3::from(light.attenuation),
            specular_cut: specular_cut(m.shininess),
            shininess_int: whole_power(m.shininess),
        }
    }

    /// `rv^α` for `rv` in [0, 1].
    #[cfg(test)]
    fn specular_power(&self, rv: f32) -> f32 {
        power(rv, self.shininess, self.shininess_int)
    }

    /// `f_att = min(1, 1 / (c0 + c1·d + c2·d²))`, computed as 1 wherever
    /// the denominator is ≤ 1 (where the `min` gives 1 anyway) or NaN, so
    /// a denominator of 0 — a light on the surface with c0 = 0 — gives 1,
    /// never ∞ or NaN; `1/den` only above 1.
    #[must_use]
    #[inline]
    pub fn attenuation_at(&self, d: f32) -> f32 {
        let k = self.attenuation;
        let den = k.x + k.y * d + k.z * d * d;
        if den > 1.0 { 1.0 / den } else { 1.0 }
    }
}

/// `α` as a whole power from 1 to 256, or 0 (see
/// [`Lighting::shininess_int`]).
#[must_use]
pub fn whole_power(alpha: f32) -> u32 {
    if (1.0..=256.0).contains(&alpha) && alpha.fract() == 0.0 {
        alpha as u32
    } else {
        0
    }
}

/// The `R·V` under which `(R·V)^α < 1e-6` (0 for `α = 0`, where the
/// power is 1 everywhere, and for NaN).
#[must_use]
pub fn specular_cut(alpha: f32) -> f32 {
    if alpha > 0.0 {
        1e-6f32.powf(1.0 / alpha)
    } else {
        0.0
    }
}

/// Evaluate the model. `DIFFUSE` and `SPECULAR` select the terms compiled
/// in; the ambient term is a constant add (zero when off). `n`, `l`, `v`
/// must be unit vectors (the callers normalise safely).
#[must_use]
#[inline(always)]
pub fn illuminate<const DIFFUSE: bool, const SPECULAR: bool>(
    k: &Lighting,
    n: Vec3,
    l: Vec3,
    v: Vec3,
    f_att: f32,
) -> Vec3 {
    let (n, l) = (Vec3A::from(n), Vec3A::from(l));
    illuminate_facing::<DIFFUSE, SPECULAR>(&LightingSimd::from(k), Facing::new(n, l), v.into(), f_att).into()
}

/// The part of the model that depends only on `N` and `L`: `N·L` and the
/// reflection `R`. Constant over a flat-shaded triangle in a parallel
/// light, so computed once per triangle there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Facing {
    /// `N·L`.
    pub ndl: f32,
    /// `R = 2(N·L)N − L`.
    pub r: Vec3A,
}

impl Facing {
    /// From unit `n` and `l`.
    #[must_use]
    #[inline(always)]
    pub fn new(n: Vec3A, l: Vec3A) -> Self {
        let ndl = n.dot(l);
        Facing {
            ndl,
            r: 2.0 * ndl * n - l,
        }
    }
}

/// [`Lighting`] as SIMD vectors, copied into a shader so its loop keeps
/// them in registers.
#[derive(Clone, Copy, Debug)]
pub struct LightingSimd {
    pub(crate) ambient: Vec3A,
    pub(crate) diffuse: Vec3A,
    pub(crate) specular: Vec3A,
    pub(crate) color: Vec3A,
    pub(crate) shininess: f32,
    pub(crate) specular_cut: f32,
    pub(crate) shininess_int: u32,
}

impl From<&Lighting> for LightingSimd {
    #[inline(always)]
    fn from(k: &Lighting) -> Self {
        LightingSimd {
            ambient: k.ambient.into(),
            diffuse: k.diffuse.into(),
            specular: k.specular.into(),
            color: k.color.into(),
            shininess: k.shininess,
            specular_cut: k.specular_cut,
            shininess_int: k.shininess_int,
        }
    }
}

/// The model from a precomputed [`Facing`] (what [`illuminate`] calls).
#[must_use]
#[inline(always)]
pub fn illuminate_facing<const DIFFUSE: bool, const SPECULAR: bool>(
    k: &LightingSimd,
    f: Facing,
    v: Vec3A,
    f_att: f32,
) -> Vec3A {
    let mut sum = k.ambient;
    if (DIFFUSE || SPECULAR) && f.ndl > 0.0 {
        let mut direct = Vec3A::ZERO;
        if DIFFUSE {
            direct += k.diffuse * f.ndl;
        }
        if SPECULAR {
            // Clamped before the power: a negative base would give NaN.
            let rv = f.r.dot(v).clamp(0.0, 1.0);
            if rv >= k.specular_cut {
                direct += k.specular * power(rv, k.shininess, k.shininess_int);
            }
        }
        sum += f_att * direct;
    }
    (k.color * sum).clamp(Vec3A::ZERO, Vec3A::ONE)
}

/// `rv^α` for `rv` in [0, 1]: by squaring when `α` is whole (`int`, see
/// [`Lighting::shininess_int`]), else `powf`.
#[inline(always)]
fn power(rv: f32, alpha: f32, int: u32) -> f32 {
    if int == 0 {
        return rv.powf(alpha);
    }
    squaring(rv, 1.0, int)
}

/// `base^e` by squaring, `one` the unit of `T`: the same multiplications
/// in the same order for a float and for lanes of floats, so the two
/// agree bit for bit.
#[inline(always)]
pub(crate) fn squaring<T: Copy + std::ops::Mul<Output = T>>(base: T, one: T, e: u32) -> T {
    let (mut e, mut base, mut acc) = (e, base, one);
    while e > 0 {
        if e & 1 == 1 {
            acc = acc * base;
        }
        base = base * base;
        e >>= 1;
    }
    acc
}

/// [`illuminate`] with the terms chosen at run time (for per-triangle and
/// per-vertex evaluation, where the branch is not in a hot loop).
#[must_use]
pub fn illuminate_dyn(k: &Lighting, terms: Terms, n: Vec3, l: Vec3, v: Vec3, f_att: f32) -> Vec3 {
    match (terms.diffuse, terms.specular) {
        (true, true) => illuminate::<true, true>(k, n, l, v, f_att),
        (true, false) => illuminate::<true, false>(k, n, l, v, f_att),
        (false, true) => illuminate::<false, true>(k, n, l, v, f_att),
        (false, false) => illuminate::<false, false>(k, n, l, v, f_att),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k(c: f32, ka: f32, kd: f32, ks: f32, alpha: f32) -> Lighting {
        Lighting {
            color: Vec3::splat(c),
            ambient: Vec3::splat(ka),
            diffuse: Vec3::splat(kd),
            specular: Vec3::splat(ks),
            shininess: alpha,
            attenuation: Vec3::new(1.0, 0.0, 0.0),
            specular_cut: specular_cut(alpha),
            shininess_int: whole_power(alpha),
        }
    }

    fn close(a: Vec3, b: f32) {
        assert!((a - Vec3::splat(b)).abs().max_element() < 1e-6, "{a} ≠ {b}");
    }

    #[test]
    fn head_on_light_is_the_sum_of_the_terms() {
        // N = L = V: N·L = 1, R = N, R·V = 1.
        let m = k(1.0, 0.1, 0.5, 0.4, 10.0);
        close(illuminate::<true, true>(&m, Vec3::Z, Vec3::Z, Vec3::Z, 1.0), 1.0);
        close(illuminate::<true, false>(&m, Vec3::Z, Vec3::Z, Vec3::Z, 1.0), 0.6);
        close(illuminate::<false, true>(&m, Vec3::Z, Vec3::Z, Vec3::Z, 1.0), 0.5);
        close(
            illuminate::<false, false>(&m, Vec3::Z, Vec3::Z, Vec3::Z, 1.0),
            0.1,
        );
    }

    #[test]
    fn sixty_degrees_by_hand() {
        // L at 60° from N in the xz-plane: N·L = 0.5, R = (−sin 60, 0, 0.5),
        // V = N: R·V = 0.5, so I = c·(0.1 + f·(0.5·0.5 + 0.4·0.5^4)).
        let m = k(0.8, 0.1, 0.5, 0.4, 4.0);
        let l = Vec3::new(60f32.to_radians().sin(), 0.0, 0.5);
        let f = 0.5;
        let expected = 0.8 * (0.1 + f * (0.5 * 0.5 + 0.4 * 0.5f32.powi(4)));
        close(illuminate::<true, true>(&m, Vec3::Z, l, Vec3::Z, f), expected);
    }

    #[test]
    fn light_behind_the_surface_gives_no_specular_and_no_negative_light() {
        let m = k(1.0, 0.1, 0.5, 0.4, 1.0);
        // N·L < 0 while R·V would be positive: only ambient remains.
        let l = Vec3::new(0.0, 0.6, -0.8);
        let v = Vec3::new(0.0, -0.6, -0.8);
        close(illuminate::<true, true>(&m, Vec3::Z, l, v, 1.0), 0.1);
        close(illuminate::<true, true>(&m, Vec3::Z, -Vec3::Z, Vec3::Z, 1.0), 0.1);
    }

    #[test]
    fn shininess_zero_and_huge() {
        let m = k(1.0, 0.0, 0.0, 0.5, 0.0);
        // max(R·V, 0)^0 = 1 wherever N·L > 0, even looking away from R.
        let l = Vec3::new(0.6, 0.0, 0.8);
        close(illuminate::<false, true>(&m, Vec3::Z, l, -Vec3::X, 1.0), 0.5);
        let m = k(1.0, 0.0, 0.0, 0.5, 1e30);
        close(illuminate::<false, true>(&m, Vec3::Z, Vec3::Z, Vec3::Z, 1.0), 0.5);
        let off = illuminate::<false, true>(&m, Vec3::Z, l, Vec3::Z, 1.0);
        close(off, 0.0);
    }

    #[test]
    fn attenuation_with_the_light_on_the_surface() {
        let mut m = k(1.0, 0.0, 1.0, 0.0, 1.0);
        m.attenuation = Vec3::new(0.0, 1.0, 0.0); // c0 = 0
        assert_eq!(m.attenuation_at(0.0), 1.0, "1/0 is capped at 1, not inf or NaN");
        assert_eq!(m.attenuation_at(0.5), 1.0);
        assert_eq!(m.attenuation_at(4.0), 0.25);
        m.attenuation = Vec3::new(0.0, 0.0, 0.0);
        assert_eq!(m.attenuation_at(0.0), 1.0);
        m.attenuation = Vec3::new(1.0, 0.0, 0.25);
        assert_eq!(m.attenuation_at(2.0), 0.5);
    }

    #[test]
    fn zero_normals_and_colours_above_one_stay_finite_and_clamped() {
        let m = k(1.0, 0.2, 1.0, 1.0, 8.0);
        let out = illuminate::<true, true>(&m, Vec3::ZERO, Vec3::Z, Vec3::Z, 1.0);
        close(out, 0.2);
        let bright = k(3.0, 1.0, 2.0, 2.0, 1.0);
        close(
            illuminate::<true, true>(&bright, Vec3::Z, Vec3::Z, Vec3::Z, 1.0),
            1.0,
        );
    }

    #[test]
    fn terms_parse() {
        assert_eq!(
            Terms::parse("ambient,specular").unwrap().label(),
            "ambient,specular"
        );
        assert_eq!(Terms::parse("none").unwrap().label(), "none");
        assert!(Terms::parse("ambient,shadows").is_err());
    }

    #[test]
    fn whole_powers_by_squaring_are_powf_to_2e5() {
        assert_eq!(whole_power(32.0), 32);
        assert_eq!(whole_power(32.5), 0);
        assert_eq!(whole_power(0.0), 0);
        assert_eq!(whole_power(257.0), 0);
        assert_eq!(whole_power(f32::NAN), 0);
        for alpha in 1..=256u32 {
            let m = k(1.0, 0.0, 0.0, 1.0, alpha as f32);
            assert_eq!(m.shininess_int, alpha);
            for i in 0..=200 {
                let rv = i as f32 / 200.0;
                let want = f64::from(rv).powf(f64::from(alpha));
                let got = f64::from(m.specular_power(rv));
                assert!(
                    (got - want).abs() <= 2e-5 * want + 1e-30,
                    "{rv}^{alpha}: {got} vs {want}"
                );
            }
        }
        // Fractional powers still go through powf.
        let m = k(1.0, 0.0, 0.0, 1.0, 2.5);
        assert_eq!(m.specular_power(0.25), 0.25f32.powf(2.5));
    }
}
