//! Triangle triage, four at a time: the first look at each triangle of a
//! filled pass.
//!
//! Input: the frame's triage positions ([`Lanes`]: the vertex stage's
//! fixed-point positions as `f32`, NaN outside the clip volume or beyond
//! 2²²) and a run of mesh triangles. Output ([`Triaged`]): how many are
//! certainly culled, how many are certainly visible and cover no sample
//! centre (none in their bounding box, or the one or two there, which they
//! miss), and a bit
//! mask per four of the rest, which the caller takes in order through the
//! exact per-triangle tests — or, for a triangle found covering one
//! sample, the one or one of the two centres of its box, to the
//! one-sample writer with the span the exact path would have found
//! ([`Hits`]), when the caller asks for hits.
//!
//! On a dense mesh at terminal sizes most triangles stop here: a sphere of
//! 40,000 triangles at 160×96 samples covers 2,700 samples, so nine in ten
//! triangles that reach this stage are culled or cover nothing. Four
//! triangles share one set of SIMD lanes (glam's `Vec4`): their corners are
//! gathered, and the facing test and the box test run once for all four.
//! Where a visible lane's box holds exactly one sample centre — most of
//! those that reach a sample at all — the fill's own test of that centre
//! (its three edges and the top-left rule) runs in the lanes too: a
//! triangle missing it is settled here, as the exact path would settle it
//! after a second facing test, an `i64` box and an edge setup.
//!
//! Exactness. The positions are integers under 2²² in magnitude, so edge
//! vectors and `(c − 128)/256` are exact in `f32`, and so is the box
//! test. The signed area `a − b` (`a = e₁ₓ·e₂ᵧ`, `b = e₁ᵧ·e₂ₓ`) is not, but
//! its sign is: rounding is monotonic, so `a > b` gives `fl(a) ≥ fl(b)`,
//! and the rounded difference of two floats has the sign of their exact
//! difference. So a positive computed area means a positive exact one,
//! a negative one a negative one; zero (the products rounded to the same
//! float) decides nothing, and the triangle is passed on. A NaN corner
//! makes the area NaN, which passes such a triangle on too. The test of
//! the one centre runs only on boxes at most [`SMALL`] wide and tall,
//! where every edge value is an integer under 2²², and so exact. Triage
//! thus decides nothing the exact tests (`cull::visible_fixed`,
//! `exact::candidates`) would decide differently: it only decides less.
//! Cost (callgrind, the torus at 160×96): about 34 instructions per
//! triangle (a corner's `[x, y]` is one 8-byte load, two of them a vector
//! split into its even and odd lanes, 3.4 a triangle fewer than gathering
//! x and y apart), and 67 more for the third of the fours with a visible
//! lane that may cover a sample (the one-centre test); against 50
//! (culled) to 150 (visible) for the exact tests one triangle at a time.
//! A four whose lanes are all back-facing stops after the facing test:
//! about 17 instructions a triangle, for the 48% of the fours that are so
//! on the sphere at 160×96 (its clusters near the silhouette are not
//! culled whole, and two thirds of a sphere seen from distance 3 face
//! away). That early exit took 3.5% off the sphere's frame and 0.9% off
//! the torus's.
//! The passed-on ones pay both, which is why only clusters of tiny
//! triangles are triaged ([`Tiny`]).
//!
//! Hits. A triangle whose one centre the lanes find covered was passed on
//! too, and the exact path then found the same sample after a second
//! facing test, an `i64` box and an edge setup (~150 instructions). The
//! lanes already hold what its span needs: the centre, the three edge
//! values there and the area, integers under 2²² and so exact. They are
//! stored a vector at a time ([`HitFour`], 96 bytes a four), for every
//! four with a visible lane, the index moved on only past fours with a
//! hit: a branch on which lanes hit mispredicted more than the writes
//! cost. The weights are computed, as the exact path computes them, only
//! for the hits (`Hits::span`). The sphere at 160×96: 3.29 → 3.17 M
//! instructions a frame (−3.6%) and 6.6% fewer mispredicted branches; the
//! torus −3.1% and −13%; the 640×480 frames ±0.1%.
//!
//! Boxes of two centres (side by side, or one above the other), in runs
//! of clusters of a sample a triangle or more ([`PAIRS`]): the second
//! centre is tested as the first, and a triangle that covers neither is
//! settled, one that covers one is a hit. On the sphere at 160×96 such
//! boxes were about 580 triangles a frame through the fill (~430
//! instructions each), 97% of them covering one sample or none: 3.17 → 3.04 M
//! instructions and 17% fewer mispredicted branches. The torus at 160×96,
//! whose triangles are a fifth of a sample, has few such boxes and runs
//! without the test; the extra code still costs it +1.5% instructions
//! (and no time: −2 to −3% CPU time, with the hits above).

use glam::{BVec4A, Vec3A, Vec4};

use super::vertex::{Lanes, ROUND_MAGIC, from_magic_sum};
use crate::raster::Span;

mod boxes;

pub use boxes::{Boxes, plane_box, triage_boxes};

/// What triage found in a run of triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Triaged {
    /// Culled (back-facing or edge-on on the snapped area).
    pub culled: u64,
    /// Visible, inside the clip volume, and no sample centre covered.
    pub empty: u64,
    /// How many masks (one per four triangles) were written.
    pub groups: usize,
    /// How many fours have a hit.
    pub hits: usize,
}

/// Triage `tris` (whose corners index `xy`) for a `width × height` sample
/// grid. Per four triangles, a mask of those passed on is written to the
/// start of `rest` (grown if shorter): bit t for triangle `4k + t`. A
/// run's last one to three triangles are passed on as they are. With
/// `HITS`, a triangle found covering one sample — the one centre of its
/// box, or (with `pairs`) one of its two — sets bit `4 + t` instead, and
/// its span is kept in `hits` ([`Hits::span`]). `pairs`: test boxes of
/// two centres ([`Tiny::holds`]).
#[must_use]
pub fn triage<const HITS: bool>(
    xy: &Lanes,
    tris: &[[u32; 3]],
    (width, height): (u32, u32),
    rest: &mut Vec<u8>,
    hits: &mut Hits,
    pairs: bool,
) -> Triaged {
    let groups = masks_for(tris, rest);
    if HITS {
        hits.ensure(groups);
    }
    let mut found = 0usize;
    let grid = last_centres(width, height);
    // Indices are below the vertex count, which the lanes' power-of-two
    // length covers: masked, they need no bounds check.
    let mask = xy.mask();
    let pts = &xy.xy[..=mask];
    // Counted in lanes (SSE2 has no population count): a lane's count
    // stays below 2²⁴, exact in f32, for any run of fewer than 2²⁶
    // triangles ([`MAX_RUN`] keeps them under 2²⁴); the lanes are added
    // as integers.
    let (mut culled, mut empty) = (Vec4::ZERO, Vec4::ZERO);
    let mut missed = 0u64;
    let quads = tris.chunks_exact(4);
    let tail = quads.remainder().len();
    for (g, (four, out)) in quads.zip(rest.iter_mut()).enumerate() {
        let p = corners(four, pts, mask);
        let v = classify(&p, grid);
        // All four back-facing (common beside the silhouette): nothing
        // else to find, and the box and centre tests are skipped.
        if v.culled.all() {
            culled += Vec4::ONE;
            *out = 0;
            continue;
        }
        culled += Vec4::select(v.culled, Vec4::ONE, Vec4::ZERO);
        empty += Vec4::select(v.empty, Vec4::ONE, Vec4::ZERO);
        let mut passed = (!(v.culled | v.empty)).bitmask();
        let open = v.open.bitmask();
        let mut hit = 0;
        if open != 0 {
            let few = few_centres(&p, &v, pairs);
            let m = few.missed & open;
            missed += u64::from(m.count_ones());
            passed &= !m;
            if HITS {
                // Written for every four with a visible lane, kept (the
                // index moved on) where one hit: which do is data, and a
                // branch on it cost more than the writes.
                hit = few.covered & open;
                passed &= !hit;
                let (t, (x, y)) = (&few.t, few.at);
                let lanes = [x, y, t.to_1, t.to_2, t.to_0, -t.area].map(|v| v.to_array());
                hits.put(g, found, HitFour { lanes });
                found += usize::from(hit != 0);
            }
        }
        *out = (passed | hit << 4) as u8;
    }
    pass_tail(tail, groups, rest);
    let sum = |v: Vec4| v.to_array().iter().map(|&c| c as u64).sum::<u64>();
    Triaged {
        culled: sum(culled),
        empty: sum(empty) + missed,
        groups,
        hits: found,
    }
}

/// `rest` grown to hold a mask for each four of `tris` (the last one to
/// three as a four of their own); their number.
#[inline(always)]
fn masks_for(tris: &[[u32; 3]], rest: &mut Vec<u8>) -> usize {
    let groups = tris.len().div_ceil(4);
    if rest.len() < groups {
        rest.resize(groups, 0);
    }
    groups
}

/// A run's last `tail` triangles (one to three, or none), in the last of
/// its `groups` masks: passed on as they are.
#[inline(always)]
fn pass_tail(tail: usize, groups: usize, rest: &mut [u8]) {
    if tail > 0 {
        rest[groups - 1] = (1u8 << tail) - 1;
    }
}

/// The last sample column and row of a `width × height` grid, in lanes.
#[inline(always)]
fn last_centres(width: u32, height: u32) -> (Vec4, Vec4) {
    (Vec4::splat(width as f32 - 1.0), Vec4::splat(height as f32 - 1.0))
}

/// The visible triangles of a four that cover one sample centre of their
/// box alone, found by triage: per lane, the sample, the edge values there
/// and the area, from which [`Hits::span`] weighs it as the exact path
/// does. Written a vector at a time for every four with a visible lane.
#[derive(Clone, Copy, Debug, Default)]
pub struct HitFour {
    /// Per lane: column, row, the edge functions opposite corners 0, 1 and
    /// 2 at the sample centre (each admits it) and twice the area
    /// (positive), integers under 2²², exact in `f32`.
    lanes: [[f32; 4]; 6],
}

/// What triage found in a run, a record per four with a find: the records
/// in order, and for each four of the run the index of its own (read only
/// for the fours with a find). [`Hits`] and [`Boxes`].
#[derive(Clone, Debug, Default)]
pub struct Records<F> {
    fours: Vec<F>,
    at: Vec<u32>,
}

impl<F: Copy + Default> Records<F> {
    /// Room for a run of `groups` fours (and for the record written past
    /// the last find: every four with a visible lane writes one).
    fn ensure(&mut self, groups: usize) {
        if self.at.len() < groups {
            self.at.resize(groups, 0);
            self.fours.resize(groups + 1, F::default());
        }
    }

    /// Four `g`'s record, `four`, written as the `found`-th (kept where
    /// the caller moves `found` on).
    #[inline(always)]
    fn put(&mut self, g: usize, found: usize, four: F) {
        self.fours[found] = four;
        self.at[g] = found as u32;
    }

    /// Four `g`'s record.
    #[inline(always)]
    fn of(&self, g: usize) -> &F {
        &self.fours[self.at[g] as usize]
    }
}

/// What triage found covering one sample: a [`HitFour`] per four with a
/// hit.
pub type Hits = Records<HitFour>;

impl Hits {
    /// The one-sample span of the hit in lane `l` of four `g`:
    /// `exact::candidates`' `Candidates::One`, bit for bit. `Setup` swaps a
    /// visible triangle's corners 1 and 2 into positive area `A`, and
    /// weighs corner k by the edge opposite it, `(E as f64 · (1 / A as
    /// f64)) as f32`; these are the same integers. Its `dbary` is zero: a
    /// one-sample span's weights are read at its first sample only
    /// (`fragment::defer`). Beside it, the sample's column and row as
    /// `f32` and negated, `[x, y, −x, −y]`, for the caller's dirty
    /// rectangle: one `minps` (integer minima take six instructions in
    /// SSE2).
    #[must_use]
    #[inline(always)]
    pub fn span(&self, g: usize, l: usize) -> (Span, Vec4) {
        // Each value read where it lies (one scalar load), not its vector
        // copied out first; the column and row, integers under 2²², by
        // the bits of their sum with 1.5·2²³ (`vertex::lane_ints`), where
        // `as u32` spends six instructions on saturation.
        let (f, l) = (&self.of(g).lanes, l & 3);
        let [x, y, e0, e1, e2, area] = [0, 1, 2, 3, 4, 5].map(|k| f[k][l]);
        // Non-negative integers: the `i32` is the `u32`.
        let int = |v: f32| from_magic_sum(v + ROUND_MAGIC) as u32;
        let inv_area = 1.0 / f64::from(area);
        let w = |e: f32| weight(e, inv_area);
        let span = Span {
            y: int(y),
            x0: int(x),
            len: 1,
            bary: Vec3A::new(w(e0), w(e1), w(e2)),
            dbary: Vec3A::ZERO,
        };
        (span, Vec4::new(x, y, -x, -y))
    }
}

/// The exact fill's weight of an edge value `e` (an integer) under
/// `1 / A` in `f64`: `(E as f64 · (1 / A as f64)) as f32`.
#[must_use]
#[inline(always)]
fn weight(e: f32, inv_area: f64) -> f32 {
    (f64::from(e) * inv_area) as f32
}

/// The most triangles the pipeline triages in one call. Its counts in
/// lanes would stay exact up to 2²⁶; the bound is what keeps [`Hits`]
/// small (96 bytes a four of the run: 96 KiB) whatever the mesh. (With
/// runs of up to 2²⁴, the million-triangle sphere's frame took 44.3 M
/// instructions, 44.0 M with this bound: its records no longer fit a
/// cache.)
pub const MAX_RUN: usize = 1 << 12;

/// Which clusters are tiny enough on a `w × h` sample grid under one
/// object's clip matrix for triage to pay: at most [`TINY`] samples per
/// triangle on average, estimated from the bounding sphere. (On larger
/// ones most visible triangles cover a sample and are passed on, and
/// triage only adds its cost to theirs.) Built once per object.
#[derive(Clone, Copy, Debug)]
pub struct Tiny {
    m: glam::Mat4,
    /// w's change per object-space unit (the model's scale included; 0
    /// for an orthographic camera, whose w is 1).
    w_rate: f32,
    /// Samples per object-space unit at depth 1, the larger of x and y.
    scale: f32,
}

impl Tiny {
    /// The test for clip matrix `m` on a `w × h` sample grid.
    #[must_use]
    pub fn new(m: &glam::Mat4, (w, h): (u32, u32)) -> Self {
        let row = |k: usize| glam::Vec3::new(m.x_axis[k], m.y_axis[k], m.z_axis[k]).length();
        Tiny {
            m: *m,
            w_rate: row(3),
            scale: (row(0) * w as f32).max(row(1) * h as f32) * 0.5,
        }
    }

    /// How cluster `c` is drawn: triaged as tiny, with its boxes of two
    /// sample centres tested too from [`PAIRS`] samples a triangle (on
    /// smaller ones such boxes are rare, and the test's mask cost every
    /// four more than it saved); triaged with its boxes covered in lanes
    /// up to [`BOXES`]; else one by one.
    #[must_use]
    pub fn holds(&self, c: &crate::mesh::cluster::Cluster) -> Kind {
        let r = c.radius as f32;
        // The nearest depth of the sphere.
        let depth = (self.m * c.centre.as_vec3().extend(1.0)).w - r * self.w_rate;
        let radius = r * self.scale / depth;
        let per_triangle = std::f32::consts::PI * radius * radius / (c.end - c.start) as f32;
        match depth > 0.0 {
            true if per_triangle <= TINY => Kind::Tiny {
                pairs: per_triangle >= PAIRS,
            },
            true if per_triangle <= BOXES => Kind::Boxes,
            _ => Kind::OneByOne,
        }
    }
}

/// How the triangles of a cluster are drawn ([`Tiny::holds`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Each by the exact tests.
    OneByOne,
    /// Triaged, boxes of one (and with `pairs` of two) sample centres
    /// settled in lanes ([`triage`]).
    Tiny {
        /// Boxes of two centres tested too.
        pairs: bool,
    },
    /// Triaged, boxes of up to eight by eight centres covered in lanes
    /// ([`triage_boxes`]).
    Boxes,
}

impl Kind {
    /// The kind of a run of this kind and then `next`, if they make one.
    #[must_use]
    pub fn then(self, next: Kind) -> Option<Kind> {
        match (self, next) {
            (Kind::Tiny { pairs: a }, Kind::Tiny { pairs: b }) => Some(Kind::Tiny { pairs: a || b }),
            (Kind::Boxes, Kind::Boxes) => Some(Kind::Boxes),
            _ => None,
        }
    }
}

/// Samples per triangle up to which a cluster is triaged ([`Tiny`]): 5,
/// since the boxes' scan skips its bounds tests (`boxes.rs`). Callgrind,
/// sphere and torus at 640×480: 17.275 and 25.673 M a frame at 6; 17.260
/// and 25.253 M at 5; 17.257 and 25.316 M at 4; at 3 the sphere at 160×96
/// 2.439 → 2.625 M; at 8 the torus at 640×480 29.910 M (the estimate from
/// the bounding sphere is coarse: a cluster's kind changes in steps, and
/// 5.25 and 5.5 measured 25.276 and 25.357 M). Other sizes and meshes
/// checked: within ±0.2%. (6 from when triage settled one-sample
/// triangles and boxes of two itself, 3 before: 6 took the sphere at
/// 160×96 another −4.1% instructions and −38% mispredicted branches, the
/// torus at 640×480 −0.5% and −8%; 10 cost that torus +3.9%.)
pub const TINY: f32 = 5.0;

/// Samples per triangle up to which a cluster that is not tiny has its
/// boxes covered in lanes ([`Tiny::holds`]).
pub const BOXES: f32 = 200.0;

/// Samples per triangle from which triage tests boxes of two centres
/// ([`Tiny::holds`]).
pub const PAIRS: f32 = 1.0;

/// The indices of the triangles `masks` (from [`triage`], over a run of
/// `len`) passed on, in order (the pipeline walks the bits itself).
#[cfg(test)]
fn passed_on(masks: &[u8], len: usize) -> impl Iterator<Item = usize> + '_ {
    masks.iter().enumerate().flat_map(move |(k, &m)| {
        (0..4)
            .filter(move |t| m >> t & 1 == 1)
            .map(move |t| 4 * k + t)
            .filter(move |&i| i < len)
    })
}

/// The three corners of four triangles, as x and y lanes ([`gather`]).
#[inline(always)]
fn corners(four: &[[u32; 3]], pts: &[[f32; 2]], mask: usize) -> [(Vec4, Vec4); 3] {
    let corner = |c| gather(four, c, pts, mask);
    [corner(0), corner(1), corner(2)]
}

/// Corner `c` of four triangles, as x and y lanes. The loads are written
/// out: as an array `map` (`[0, 1, 2, 3].map(…)`) they took 1.5% fewer
/// instructions on the sphere at 160×96 (LLVM then interleaved the four
/// triangles' loads corner by corner, and spilled less), until the
/// boxed runs' path (`boxes`) was added beside the tiny runs' in the
/// triangle loop: the `map` was then left out of line, a call per
/// corner, +35% on that frame.
#[inline(always)]
fn gather(four: &[[u32; 3]], c: usize, pts: &[[f32; 2]], mask: usize) -> (Vec4, Vec4) {
    let at = |t: usize| pts[four[t][c] as usize & mask];
    let p = [at(0), at(1), at(2), at(3)];
    // Two pairs a vector (two 8-byte loads), then the even and odd lanes.
    let (a, b): (Vec4, Vec4) = (bytemuck::cast([p[0], p[1]]), bytemuck::cast([p[2], p[3]]));
    (Vec4::new(a.x, a.z, b.x, b.z), Vec4::new(a.y, a.w, b.y, b.w))
}

/// What [`classify`] finds in four lanes.
struct Verdict {
    /// Certainly culled.
    culled: BVec4A,
    /// Certainly visible with no sample centre in the box.
    empty: BVec4A,
    /// Visible, with some (for [`few_centres`]).
    open: BVec4A,
    /// The box's sample columns and rows.
    cols: Centres,
    rows: Centres,
    /// The box's width and height, in fixed-point units.
    size: (Vec4, Vec4),
}

/// Four triangles' corners `(x, y)` → their [`Verdict`], on a grid whose
/// last column and row are `grid`.
#[inline(always)]
fn classify(p: &[(Vec4, Vec4); 3], (last_x, last_y): (Vec4, Vec4)) -> Verdict {
    let [(x0, y0), (x1, y1), (x2, y2)] = *p;
    let (e1x, e1y, e2x, e2y) = edges(p);
    let (a, b) = (e1x * e2y, e1y * e2x);
    // Its sign is exact (see the module docs); `cull::visible_fixed`:
    // visible where it is negative.
    let area = a - b;
    let visible = area.cmplt(Vec4::ZERO);
    let (lo, hi) = (
        (x0.min(x1).min(x2), y0.min(y1).min(y2)),
        (x0.max(x1).max(x2), y0.max(y1).max(y2)),
    );
    let (cols, rows) = (centres(lo.0, hi.0, last_x), centres(lo.1, hi.1, last_y));
    let some = cols.some & rows.some;
    Verdict {
        culled: area.cmpgt(Vec4::ZERO),
        empty: visible & !some,
        open: visible & some,
        cols,
        rows,
        size: (hi.0 - lo.0, hi.1 - lo.1),
    }
}

/// Lanes of four triangles (corners `p`, their [`classify`] verdict `v`)
/// whose box, within [`SMALL`], holds one or two sample centres: those
/// that cover none of them (`missed`), and those that cover exactly one
/// (`covered`), with that centre (`at`: column and row) and the edge
/// values there; read only for visible lanes. A box of two covered at
/// both is neither: the exact path draws it. (Out of line it cost more:
/// every vector register is the caller's to save.)
#[inline(always)]
fn few_centres(p: &[(Vec4, Vec4); 3], v: &Verdict, pairs: bool) -> Few {
    let small = v.size.0.cmple(Vec4::splat(SMALL)) & v.size.1.cmple(Vec4::splat(SMALL));
    let one = v.cols.one & v.rows.one & small;
    let centre = |(x, y): (Vec4, Vec4)| (x * 256.0 + 128.0, y * 256.0 + 128.0);
    let a = (v.cols.last, v.rows.last);
    let (in_a, t_a) = covers(p, centre(a));
    let alone = |t_a| Few {
        missed: (one & !in_a).bitmask(),
        covered: (one & in_a).bitmask(),
        at: a,
        t: t_a,
    };
    if !pairs {
        return alone(t_a);
    }
    // Two centres side by side or one above the other: the other is the
    // box's last but one column or row. (Visible lanes only: back-facing
    // ones would take the second test for nothing.)
    let (wide, tall) = (
        v.cols.two() & v.rows.one & small & v.open,
        v.cols.one & v.rows.two() & small & v.open,
    );
    let two = wide | tall;
    if !two.any() {
        return alone(t_a);
    }
    let step = |m: BVec4A| Vec4::select(m, Vec4::ONE, Vec4::ZERO);
    let b = (a.0 - step(wide), a.1 - step(tall));
    let (in_b, t_b) = covers(p, centre(b));
    // Where a box of two is covered at its other centre alone, that one.
    let at_b = two & in_b & !in_a;
    let pick = |x: Vec4, y: Vec4| Vec4::select(at_b, y, x);
    Few {
        missed: ((one & !in_a) | (two & !in_a & !in_b)).bitmask(),
        covered: ((one & in_a) | (two & (in_a ^ in_b))).bitmask(),
        at: (pick(a.0, b.0), pick(a.1, b.1)),
        t: EdgeValues {
            to_0: pick(t_a.to_0, t_b.to_0),
            to_1: pick(t_a.to_1, t_b.to_1),
            to_2: pick(t_a.to_2, t_b.to_2),
            area: t_a.area,
        },
    }
}

/// What [`few_centres`] finds.
struct Few {
    /// Lanes that cover none of their box's one or two centres.
    missed: u32,
    /// Lanes that cover exactly one of them,
    covered: u32,
    /// its column and row,
    at: (Vec4, Vec4),
    /// and the edge values there.
    t: EdgeValues,
}

/// Four triangles' edge functions at a sample centre (see [`covers`]) and
/// their signed areas, each an integer under 2²² where [`SMALL`] holds.
struct EdgeValues {
    /// The edge from corner 1 to corner 0.
    to_0: Vec4,
    /// From corner 2 to corner 1.
    to_1: Vec4,
    /// From corner 0 to corner 2.
    to_2: Vec4,
    /// `cross(p₁ − p₀, p₂ − p₀)`, negative for a visible triangle.
    area: Vec4,
}

/// Boxes at most this many fixed-point units (four samples) wide and tall
/// have their one sample centre tested here: every edge value is then an
/// integer under 2²² in magnitude, exact in `f32`.
const SMALL: f32 = 1024.0;

/// The sample centres `256·k + 128` (`k` in `0..=last`) in `[lo, hi]` of
/// four lanes.
struct Centres {
    /// Some `k`.
    some: BVec4A,
    /// Exactly one `k` (read where `some`).
    one: BVec4A,
    /// The least `k` as a bound, not rounded (for [`Centres::two`]).
    from: Vec4,
    /// The largest `k` (read where `some`).
    last: Vec4,
}

impl Centres {
    /// Exactly two `k` where not [`Centres::one`] (read where `some`):
    /// none in `[a, top − 2]`. Computed only where asked, for the fours
    /// with a visible lane.
    #[inline(always)]
    fn two(&self) -> BVec4A {
        !self.one & (self.last - Vec4::splat(2.0)).cmplt(self.from)
    }
}

/// The `k` of [`Centres`] for fixed-point integers `lo ≤ hi` under 2²²:
/// integers in `[max((lo − 128)/256, 0), min(⌊(hi − 128)/256⌋, last)]`,
/// every step exact. The floor is a rounding to nearest: with
/// `hi − 128 = 256·q + r` (`0 ≤ r < 256`), `(hi − 255.5)/256` is `q` plus
/// at most 127.5/256 either way, exact in `f32` (24 bits), and adding
/// 1.5·2²³ rounds it to `q` with no tie.
#[inline(always)]
fn centres(lo: Vec4, hi: Vec4, last: Vec4) -> Centres {
    let inv = Vec4::splat(1.0 / 256.0);
    let a = ((lo - Vec4::splat(128.0)) * inv).max(Vec4::ZERO);
    let m = Vec4::splat(ROUND_MAGIC);
    let top = ((((hi - Vec4::splat(255.5)) * inv) + m) - m).min(last);
    Centres {
        some: top.cmpge(a),
        // No integer in [a, top − 1].
        one: (top - Vec4::ONE).cmplt(a),
        from: a,
        last: top,
    }
}

/// Lanes of visible triangles (corners `p`) that cover the sample centre
/// `c`: `exact::candidates`' test of its one candidate —
/// the fill's edges in its counter-clockwise order (corners 0, 2, 1) and
/// its top-left rule — in `f32`, exact for boxes within [`SMALL`].
#[inline(always)]
fn covers(p: &[(Vec4, Vec4); 3], c: (Vec4, Vec4)) -> (BVec4A, EdgeValues) {
    let (e1x, e1y, e2x, e2y) = edges(p);
    let EdgeValues {
        to_0,
        to_1,
        to_2,
        area,
    } = edge_values(p, c);
    // `exact::Edge`'s bias: a centre on an edge is inside when the edge
    // is a top or a left one, `d.y < 0 || (d.y == 0 && d.x > 0)`, that
    // is when `(d.y, −d.x)` is below zero in lexicographic order — when
    // `key(d) = 2048·d.y − d.x < 0`, as `|d.x| ≤` [`SMALL`]. Then `E` is
    // admitted when `(E, −key)` is above zero in that order, which is the
    // sign of `2²²·E − key` (`|key| < 2²²`; when `E ≠ 0` the first term
    // decides it, and rounding keeps its sign).
    let key = |dx: Vec4, dy: Vec4| dy * 2048.0 - dx;
    let (k1, k2) = (key(e1x, e1y), key(e2x, e2y));
    let s = Vec4::splat(4_194_304.0);
    let order = (to_2 * s - k2).min(to_0 * s + k1).min(to_1 * s - (k1 - k2));
    (
        order.cmpgt(Vec4::ZERO),
        EdgeValues {
            to_0,
            to_1,
            to_2,
            area,
        },
    )
}

/// Four triangles' edges from corner 0, `(e1x, e1y, e2x, e2y)`: to
/// corner 1 and to corner 2 (differences of integers under 2²², exact).
#[inline(always)]
fn edges(p: &[(Vec4, Vec4); 3]) -> (Vec4, Vec4, Vec4, Vec4) {
    let [(x0, y0), (x1, y1), (x2, y2)] = *p;
    (x1 - x0, y1 - y0, x2 - x0, y2 - y0)
}

/// Four triangles' edge functions at `c` and their signed areas
/// (integers, exact where they stay under 2²⁴).
#[inline(always)]
fn edge_values(p: &[(Vec4, Vec4); 3], c: (Vec4, Vec4)) -> EdgeValues {
    let (x0, y0) = p[0];
    let (e1x, e1y, e2x, e2y) = edges(p);
    let area = e1x * e2y - e1y * e2x;
    let (rx, ry) = (c.0 - x0, c.1 - y0);
    // E(c) = d × (c − a) for the edge a → a + d.
    let to_2 = e2x * ry - e2y * rx; // 0 → 2
    let to_0 = e1y * rx - e1x * ry; // 1 → 0
    // The three sum to twice the area (positive in the fill's order).
    let to_1 = (-area - to_2) - to_0; // 2 → 1
    EdgeValues {
        to_0,
        to_1,
        to_2,
        area,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cull;
    use crate::raster::Span;
    use crate::raster::exact::{self, lcg};
    use glam::I64Vec2;

    /// The exact per-triangle tests' verdict: culled, empty (no sample
    /// centre covered), or neither.
    fn exact_verdict(p: [I64Vec2; 3], w: u32, h: u32) -> (bool, bool) {
        let visible = cull::visible_fixed(p[0], p[1], p[2]);
        let none = exact::candidates(p, w, h) == exact::Candidates::None;
        (!visible, visible && none)
    }

    /// Triage lanes for fixed-point points (NaN at or beyond 2²²).
    fn lanes(pts: &[I64Vec2]) -> Lanes {
        let f = |c: i64, p: I64Vec2| match p.abs().max_element() < (1 << 22) {
            true => c as f32,
            false => f32::NAN,
        };
        let mut xy = Lanes {
            xy: pts.iter().map(|&p| [f(p.x, p), f(p.y, p)]).collect(),
        };
        xy.xy.resize(pts.len().next_power_of_two(), [f32::NAN; 2]);
        xy
    }

    /// Four triangles, corners `3t, 3t + 1, 3t + 2`.
    fn four() -> Vec<[u32; 3]> {
        (0..4).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect()
    }

    /// Triage `tris` over points `pts` on a `w × h` grid: the counts, and
    /// the triangles passed on.
    fn run(pts: &[I64Vec2], tris: &[[u32; 3]], w: u32, h: u32) -> (Triaged, Vec<usize>) {
        run_pairs(pts, tris, w, h, true)
    }

    /// [`run`], boxes of two centres tested or not (`pairs`).
    fn run_pairs(pts: &[I64Vec2], tris: &[[u32; 3]], w: u32, h: u32, pairs: bool) -> (Triaged, Vec<usize>) {
        // Stale masks, as a reused buffer holds them: every four's must be
        // written (a four of culled lanes too, which stops early).
        let mut rest = vec![0b1111; tris.len().div_ceil(4)];
        let got = triage::<false>(&lanes(pts), tris, (w, h), &mut rest, &mut Hits::default(), pairs);
        let passed = passed_on(&rest[..got.groups], tris.len()).collect();
        (got, passed)
    }

    #[test]
    fn triage_decides_only_what_the_exact_tests_decide() {
        let mut next = lcg(0x5851_f42d_4c95_7f2d);
        let (w, h) = (40u32, 30u32);
        let (mut decided, mut passed) = (0, 0);
        for round in 0..4000 {
            // Tiny, thin, large, off-grid and near-degenerate triangles.
            let size = [3, 40, 300, 5000, 1 << 21][next(5) as usize];
            let base = I64Vec2::new(next(60 * 256) - 10 * 256, next(50 * 256) - 10 * 256);
            let mut pts: Vec<I64Vec2> = (0..12)
                .map(|_| base + I64Vec2::new(next(size) - size / 2, next(size) - size / 2))
                .collect();
            if round % 7 == 0 {
                // Nearly collinear: the third corner close to the line of
                // the first two, where rounding could flip the sign.
                let (a, b) = (pts[0], pts[1]);
                pts[2] = a + (b - a) * 3 + I64Vec2::new(next(3) - 1, next(3) - 1);
            }
            let xy = lanes(&pts);
            let tris = four();
            let (got, passed_on) = run(&pts, &tris, w, h);
            let (mut culled, mut empty) = (0, 0);
            for (t, tri) in tris.iter().enumerate() {
                let p = tri.map(|i| pts[i as usize]);
                let (c, e) = exact_verdict(p, w, h);
                if passed_on.contains(&t) {
                    passed += 1;
                } else {
                    // Decided by triage: the exact tests agree.
                    assert!(c || e, "{p:?} was decided but is neither culled nor empty");
                    assert!(tri.iter().all(|&i| xy.xy[i as usize][0].is_finite()));
                    culled += u64::from(c);
                    empty += u64::from(e);
                    decided += 1;
                }
            }
            assert_eq!((got.culled, got.empty), (culled, empty), "round {round}");
        }
        assert!(
            decided > 8000 && passed > 2000,
            "{decided} decided, {passed} passed on"
        );
    }

    #[test]
    fn a_centre_on_an_edge_is_decided_by_the_top_left_rule() {
        // Corners on a lattice of quarter samples around the centres
        // (256·k + 128), so that edges often pass exactly through the
        // candidate centres: the ties the top-left rule settles. Triage
        // must settle every triangle of one or (testing pairs) two
        // candidates that covers none exactly as the fill's edges do, and
        // it must settle many; without pairs it passes boxes of two on.
        let mut next = lcg(0x9e37_79b9_7f4a_7c15);
        let (w, h) = (12u32, 10u32);
        let (mut ties, mut one_box_decided, mut two_box_decided) = (0, 0, 0);
        for _ in 0..6000 {
            let pts = lattice(&mut next, 9);
            let tris = four();
            let (got, passed) = run(&pts, &tris, w, h);
            let (single, _) = run_pairs(&pts, &tris, w, h, false);
            let (mut empty, mut empty_single) = (0, 0);
            for (t, tri) in tris.iter().enumerate() {
                let p = tri.map(|i| pts[i as usize]);
                let (culled, is_empty) = exact_verdict(p, w, h);
                // Triage decides boxes of one or two candidates or none;
                // the exact path decides the rest.
                let n = centres(p, w, h);
                empty += u64::from(is_empty && n <= 2);
                empty_single += u64::from(is_empty && n <= 1);
                if !culled && n == 2 {
                    assert_eq!(passed.contains(&t), !is_empty, "{p:?}");
                    two_box_decided += usize::from(is_empty);
                }
                let Some(c) = one_centre(p, w, h).filter(|_| !culled) else {
                    continue;
                };
                ties += usize::from(on_an_edge(p, c));
                // One candidate, and the triangle is visible: triage
                // decides it (within its size limit, which these meet).
                assert_eq!(passed.contains(&t), !is_empty, "{p:?} around {c:?}");
                one_box_decided += usize::from(is_empty);
            }
            assert_eq!(got.empty, empty, "{pts:?}");
            assert_eq!(single.empty, empty_single, "{pts:?}");
        }
        assert!(
            ties > 500 && one_box_decided > 1500 && two_box_decided > 500,
            "{ties} ties, {one_box_decided} and {two_box_decided} decided"
        );
    }

    /// Every hit is a visible triangle the exact path finds covering one
    /// sample (`Candidates::One`), with the same sample and the same
    /// weights bit for bit; a triangle with a hit is neither counted nor
    /// passed on; and without `HITS` the same triangles are passed on
    /// instead. Corners on a lattice of quarter
    /// samples around the centres (edges through them: the top-left
    /// rule's ties), both windings, and boxes up to and past [`SMALL`].
    #[test]
    fn a_hit_is_the_exact_paths_one_sample_bit_for_bit() {
        let mut next = lcg(0x7a3d_c8e1_42b6_f905);
        let (w, h) = (12u32, 10u32);
        let (mut hits_seen, mut ties, mut of_two) = (0, 0, 0);
        for round in 0..8000 {
            let pts = lattice(&mut next, [4, 9, 17][round % 3]);
            let tris = four();
            let xy = lanes(&pts);
            let (mut rest, mut hits) = (vec![0b1111_1111; 1], Hits::default());
            let with = triage::<true>(&xy, &tris, (w, h), &mut rest, &mut hits, true);
            let (without, passed) = run(&pts, &tris, w, h);
            assert_eq!((with.culled, with.empty), (without.culled, without.empty));
            assert_eq!(with.hits, usize::from(rest[0] >> 4 != 0));
            for (t, tri) in tris.iter().enumerate() {
                let p = tri.map(|i| pts[i as usize]);
                let (hit, on) = (rest[0] >> (4 + t) & 1 == 1, rest[0] >> t & 1 == 1);
                assert!(!(hit && on), "{p:?} both a hit and passed on");
                assert_eq!(passed.contains(&t), hit || on, "{p:?}");
                if !hit {
                    continue;
                }
                let (got, at) = hits.span(0, t);
                let exact::Candidates::One(want) = exact::candidates(p, w, h) else {
                    panic!("{p:?} is a hit, but the exact path does not find one sample");
                };
                let bits = |s: &Span| (s.x0, s.y, s.len, s.bary.to_array().map(f32::to_bits));
                assert_eq!(bits(&got), bits(&want), "{p:?}");
                let (x, y) = (want.x0 as f32, want.y as f32);
                assert_eq!(at, Vec4::new(x, y, -x, -y), "{p:?}");
                let c = I64Vec2::new(i64::from(want.x0), i64::from(want.y)) * 256 + 128;
                ties += usize::from(on_an_edge(p, c));
                hits_seen += 1;
                of_two += usize::from(centres(p, w, h) == 2);
            }
        }
        assert!(
            hits_seen > 1000 && ties > 300 && of_two > 300,
            "{hits_seen} hits ({of_two} in a box of two), {ties} on an edge"
        );
    }

    /// Twelve corners (four triangles' worth) around a sample centre of a
    /// 12×10 grid, on a lattice of quarter samples, within `reach / 2`
    /// quarters of it each way: edges often pass exactly through the
    /// centres, where the top-left rule decides.
    fn lattice(next: &mut impl FnMut(i64) -> i64, reach: i64) -> Vec<I64Vec2> {
        let base = I64Vec2::new(next(10), next(8)) * 256 + 128;
        (0..12)
            .map(|_| base + I64Vec2::new(next(reach) - reach / 2, next(reach) - reach / 2) * 64)
            .collect()
    }

    /// Whether point `c` lies on an edge of triangle `p`.
    fn on_an_edge(p: [I64Vec2; 3], c: I64Vec2) -> bool {
        (0..3).any(|k| exact::cross(p[(k + 1) % 3] - p[k], c - p[k]) == 0)
    }

    /// The columns and rows of the sample centres the triangle's box holds
    /// on a `w × h` grid.
    fn box_centres(p: [I64Vec2; 3], w: u32, h: u32) -> (Vec<i64>, Vec<i64>) {
        let (lo, hi) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
        let ks = |lo: i64, hi: i64, n: u32| {
            (0..i64::from(n))
                .filter(|k| (lo..=hi).contains(&(256 * k + 128)))
                .collect::<Vec<_>>()
        };
        (ks(lo.x, hi.x, w), ks(lo.y, hi.y, h))
    }

    /// How many sample centres the triangle's box holds.
    fn centres(p: [I64Vec2; 3], w: u32, h: u32) -> usize {
        let (xs, ys) = box_centres(p, w, h);
        xs.len() * ys.len()
    }

    /// The centre of the one sample whose centre the triangle's box
    /// holds on a `w × h` grid, if it holds exactly one.
    fn one_centre(p: [I64Vec2; 3], w: u32, h: u32) -> Option<I64Vec2> {
        match box_centres(p, w, h) {
            (xs, ys) if xs.len() == 1 && ys.len() == 1 => {
                Some(I64Vec2::new(256 * xs[0] + 128, 256 * ys[0] + 128))
            }
            _ => None,
        }
    }

    /// `(g, x, y)` with `p·x + q·y = g = gcd(p, q)`.
    fn ext_gcd(p: i64, q: i64) -> (i64, i64, i64) {
        match q {
            0 => (p, 1, 0),
            _ => {
                let (g, x, y) = ext_gcd(q, p.rem_euclid(q));
                (g, y, x - p.div_euclid(q) * y)
            }
        }
    }

    #[test]
    fn a_large_box_with_one_centre_in_the_grid_is_left_to_the_exact_path() {
        // Long slivers from far outside the grid's top-left corner to just
        // inside it, one edge exactly through the centre (128, 128), the
        // only one the clipped box holds: the edge values there are far
        // beyond 2²⁴, where f32 would round the tie, so triage may decide
        // such a triangle only as the exact tests do (it passes it on).
        let mut next = lcg(0x3c6e_f372_fe94_f82b);
        let centre = I64Vec2::splat(128);
        let (mut visible, mut passed) = (0, 0);
        for _ in 0..3000 {
            let pts: Vec<I64Vec2> = (0..4)
                .flat_map(|_| {
                    let s = I64Vec2::new(next(64) + 1, next(64) + 1);
                    let far = centre - s * (next(1 << 14) + 64);
                    let third = far + I64Vec2::new(next(1024) - 512, next(1024) - 512);
                    [far, centre + s, third]
                })
                .collect();
            // Both windings over the run: half of each four visible.
            let tris: Vec<[u32; 3]> = (0..4)
                .map(|t| match t % 2 {
                    0 => [3 * t, 3 * t + 1, 3 * t + 2],
                    _ => [3 * t, 3 * t + 2, 3 * t + 1],
                })
                .collect();
            let (_, kept) = run(&pts, &tris, 8, 8);
            for (t, tri) in tris.iter().enumerate() {
                let p = tri.map(|i| pts[i as usize]);
                let (culled, empty) = exact_verdict(p, 8, 8);
                visible += usize::from(!culled);
                match kept.contains(&t) {
                    true => passed += usize::from(!culled),
                    false => assert!(culled || empty, "{p:?} decided, but it covers the centre"),
                }
            }
        }
        assert!(
            visible > 5000 && passed > 2000,
            "{visible} visible, {passed} passed on"
        );
    }

    #[test]
    fn slivers_far_out_keep_their_exact_sign() {
        // Integer triangles with edges up to about 2²¹ long and an exact
        // area of gcd(p, q) — mostly 1 — where the f32 products round by up
        // to 2¹⁸: the computed area is mostly 0 (passed on), and where it
        // is not, its sign must be the exact one.
        let mut next = lcg(0x2f6b_1d3c_95e4_a7c3);
        let r = 1 << 20;
        let (mut decided, mut slivers) = (0, 0);
        for _ in 0..20_000 {
            let (p, q) = (next(2 * r) - r, next(2 * r) - r);
            let (g, x, y) = ext_gcd(p, q);
            if g == 0 || g.abs() > 4 {
                continue;
            }
            // p·s − q·r' = g with (r', s) = (−y, x), moved along (p, q).
            let e1 = I64Vec2::new(p, q);
            let t = (next(5) - 2) + if x.abs() + y.abs() > 0 { 0 } else { 1 };
            let e2 = I64Vec2::new(-y, x) + e1 * t;
            if e2.abs().max_element() >= 1 << 21 {
                continue;
            }
            let a = I64Vec2::new(next(r) - r / 2, next(r) - r / 2);
            let pts = [
                a,
                a + e1,
                a + e2,
                a,
                a + e2,
                a + e1,
                a + e1,
                a,
                a + e2,
                a + e2,
                a + e1,
                a,
            ];
            let tris = four();
            let (got, kept) = run(&pts, &tris, 1 << 14, 1 << 14);
            let mut culled = 0;
            for (t, tri) in tris.iter().enumerate() {
                let p = tri.map(|i| pts[i as usize]);
                slivers += usize::from(exact::cross(p[1] - p[0], p[2] - p[0]).abs() <= 4);
                if !kept.contains(&t) {
                    decided += 1;
                    let (c, e) = exact_verdict(p, 1 << 14, 1 << 14);
                    assert!(c || e, "{p:?}");
                    culled += u64::from(c);
                }
            }
            assert_eq!(got.culled, culled, "{pts:?}");
        }
        assert!(
            slivers > 20_000 && decided > 100,
            "{slivers} slivers, {decided} decided"
        );
    }

    #[test]
    fn outside_corners_and_tails_are_passed_on_in_order() {
        let at = |x: f64, y: f64| I64Vec2::new((x * 256.0) as i64, (y * 256.0) as i64);
        // Between sample centres (k·256 + 128): no centre in the box.
        let xy = lanes(&[
            at(1.1, 1.1),
            at(1.3, 1.1),
            at(1.1, 1.3),
            I64Vec2::splat(1 << 23),
            at(5.0, 5.0),
        ]);
        let tris = [
            [0, 2, 1], // front, empty: decided
            [0, 1, 2], // back: decided
            [0, 3, 1], // a corner outside: passed on
            [0, 4, 1], // front, covers samples: passed on
            [0, 2, 1], // the tail: passed on
        ];
        let mut rest = Vec::new();
        let t = triage::<false>(&xy, &tris, (8, 8), &mut rest, &mut Hits::default(), true);
        assert_eq!(
            t,
            Triaged {
                culled: 1,
                empty: 1,
                groups: 2,
                hits: 0
            }
        );
        assert_eq!(passed_on(&rest[..2], 5).collect::<Vec<_>>(), [2, 3, 4]);
    }
}
