//! Boxes of up to eight by eight sample centres, covered in lanes: the
//! fill of small triangles, four at a time.
//!
//! Input: the frame's triage positions ([`Lanes`]) and a run of mesh
//! triangles. Output ([`Triaged`], as [`triage`](super::triage) gives
//! it): the triangles culled, those whose box covers no sample centre
//! (settled, as the fill would settle them), and, for those that cover
//! some, a record of the coverage ([`BoxFour`]: the box's first column
//! and row, the edge values at that centre, their steps, `1/A`, the
//! covered centres as masks and their count, none for a sliver), from which
//! [`Boxes::spans`] builds the fill's spans, weights bit for bit, or
//! [`Boxes::plane`] the plane writer's box (`fragment::write_box`). Triangles with a larger box, or a
//! corner outside the clip volume, are passed on to the exact path.
//!
//! At 640×480 most of the sphere's and the torus's visible triangles
//! cover a few samples in a box of a few by a few: too large for the
//! one- and two-centre tests of tiny clusters, and each was set up on its
//! own by the exact fill (three `i64` edges, the box, the rows' scans:
//! ~500 instructions with its pretest). Here the edges are set up once
//! for four triangles and every centre of the boxes is tested in lanes.
//! Exactness: a box at most [`WIDE`] units (eight samples) wide and tall
//! has edge values under 2²⁴ at every centre the lanes visit (even the
//! seven columns past a smaller box of the four), integers exact in
//! `f32` and stepped by exact additions; the top-left rule is the fill's
//! bias, `E + b ≥ 0` with `b = −1` on an edge that is neither top nor
//! left, from the same key as the one-centre test's.
//! The lanes scan the four's widest box ([`Scan`]). A centre past a
//! lane's own box lies past the triangle's corners, outside it, so one
//! of its edge values is negative (an integer, so at most −1 even with
//! the bias) and the edge test alone rejects it; only where a box was
//! cut at the grid's last column or row are the boxes' bounds tested
//! too. Per centre that leaves the three edges' minimum, its sign, the
//! bit (doubled a column) and the count: 11 operations for four lanes,
//! against 15 with the bounds tests (sphere at 640×480 −3.0% of the
//! frame's instructions, torus −2.0%).
//! What is left per triangle is the spans (or the planes): a row's covered centres are
//! contiguous (the triangle is convex), so a row of the mask is its
//! span's first column and length, and the span's weights are the exact
//! path's, `(E as f64 · (1 / A as f64)) as f32`, of the same integers
//! (each span's `E` stepped from the box's first centre in `f32`, exact —
//! edge values under 2²⁴, steps times columns or rows under 2²²:
//! in `f64` a span took 4 instructions more and a box 11). The edges'
//! steps, `1/A` and the weights' steps per column are computed in
//! [`cover`], four triangles at a time, and kept in the record: from each
//! triangle's corners in `spans` they cost a covered triangle ~25
//! instructions more and an `f64` division on the way to its weights.
//! The same record gives the plane writer its box ([`Boxes::plane`],
//! `fragment::write_box`), and [`plane_box`] covers one triangle so for
//! the fill one triangle at a time, so that both draw it alike.

use glam::{BVec4A, Vec3A, Vec4};

use super::{
    Lanes, ROUND_MAGIC, Triaged, classify, corners, from_magic_sum, last_centres, masks_for, pass_tail,
    weight,
};
use crate::pipeline::fragment::{PLANES_FROM, PlaneBox, STEADY};
use crate::raster::Span;

/// The most columns and rows of a box tested here.
const MOST: usize = 8;

/// The widest and tallest box tested here, in fixed-point units.
const WIDE: f32 = 2048.0;

/// The records of four lanes, a vector at a time: per lane, the box's
/// first column and row, the edge values there opposite corners 0, 1 and
/// 2, the covered centres, two rows of the box a lane (bit
/// `8·(row mod 2) + column`), and how many (which decides the plane
/// writer, [`Boxes::count`]: counted in the lanes, two instructions a
/// centre for four triangles, where reading the masks back cost a
/// triangle ~60).
#[derive(Clone, Copy, Debug, Default)]
pub struct BoxFour {
    lanes: [[f32; 4]; 10],
    /// Per lane, the steps per column and per row of those edge values
    /// and the weights' steps per column, `(d as f64 · (1 / A as f64)) as
    /// f32` (computed here four lanes at a time, not in [`Boxes::spans`]
    /// for each triangle from its corners).
    steps: [[f32; 4]; 9],
    /// Per lane, `1 / A` in `f64` (`A` twice the area, positive).
    inv_area: [f64; 4],
}

/// The [`BoxFour`]s of a run: one per four with a covered lane.
pub type Boxes = super::Records<BoxFour>;

/// Triage `tris` (whose corners index `xy`) for a `width × height` sample
/// grid, as [`triage`](super::triage) does, with the boxes of up to
/// [`MOST`] × [`MOST`] centres covered: per four triangles, a mask is
/// written to `rest` (grown if shorter), bit t for triangle `4k + t`
/// passed on, bit `4 + t` for one that covers some centres, kept in
/// `boxes` ([`Boxes::spans`]). A run's last one to three triangles are
/// passed on as they are.
#[must_use]
pub fn triage_boxes(
    xy: &Lanes,
    tris: &[[u32; 3]],
    (width, height): (u32, u32),
    rest: &mut Vec<u8>,
    boxes: &mut Boxes,
) -> Triaged {
    let groups = masks_for(tris, rest);
    boxes.ensure(groups);
    let grid = last_centres(width, height);
    let mask = xy.mask();
    let pts = &xy.xy[..=mask];
    let (mut culled, mut empty) = (0u64, 0u64);
    let mut found = 0;
    let quads = tris.chunks_exact(4);
    let tail = quads.remainder().len();
    for (g, (four, out)) in quads.zip(rest.iter_mut()).enumerate() {
        let p = corners(four, pts, mask);
        let v = classify(&p, grid);
        let c = v.culled.bitmask();
        culled += u64::from(c.count_ones());
        if c == 15 {
            *out = 0;
            continue;
        }
        let (mut passed, mut covered) = ((!(v.culled | v.empty)).bitmask(), 0);
        empty += u64::from(v.empty.bitmask().count_ones());
        if v.open.any() {
            let b = cover(&p, &v, grid);
            empty += u64::from(b.missed.count_ones());
            covered = b.covered;
            passed &= !(b.missed | covered);
            boxes.put(g, found, b.four);
            found += usize::from(covered != 0);
        }
        *out = (passed | covered << 4) as u8;
    }
    pass_tail(tail, groups, rest);
    Triaged {
        culled,
        empty,
        groups,
        hits: found,
    }
}

/// What [`cover`] finds in four lanes.
struct Found {
    /// Visible lanes whose box is tested here and covers no centre.
    missed: u32,
    /// Those that cover some, recorded in `four`.
    covered: u32,
    four: BoxFour,
}

/// Cover the boxes of up to [`MOST`] × [`MOST`] centres of four triangles
/// (corners `p`, verdict `v`) on a grid whose last column and row are
/// `grid` (where a box cut there has its bounds tested).
#[inline(always)]
fn cover(p: &[(Vec4, Vec4); 3], v: &super::Verdict, grid: (Vec4, Vec4)) -> Found {
    let m = Vec4::splat(ROUND_MAGIC);
    // The least centre of the box: `Centres::from` rounded up (it is a
    // multiple of 1/256; adding 127.5/256 and rounding to nearest is the
    // ceiling, with no tie, every step exact under 2²²).
    let first = |from: Vec4| ((from + Vec4::splat(127.5 / 256.0)) + m) - m;
    let (x0, y0) = (first(v.cols.from), first(v.rows.from));
    let (nx, ny) = (v.cols.last - x0 + Vec4::ONE, v.rows.last - y0 + Vec4::ONE);
    let most = Vec4::splat(MOST as f32);
    let tested = v.open
        & v.size.0.cmple(Vec4::splat(WIDE))
        & v.size.1.cmple(Vec4::splat(WIDE))
        & nx.cmple(most)
        & ny.cmple(most);
    let centre = (x0 * 256.0 + Vec4::splat(128.0), y0 * 256.0 + Vec4::splat(128.0));
    let t = super::edge_values(p, centre);
    let (e1x, e1y, e2x, e2y) = super::edges(p);
    // The edges opposite corners 2, 0 and 1: 1 → 0 (`to_0 = (c − p₀) ×
    // e₁`), 2 → 1 (`to_1`, what makes the three sum to twice the area)
    // and 0 → 2 (`to_2 = e₂ × (c − p₀)`), as vectors, and each value's
    // change per column and per row (a sample is 256 units).
    let d = [(-e1x, -e1y), (e1x - e2x, e1y - e2y), (e2x, e2y)];
    let s = Vec4::splat(256.0);
    let dx = d.map(|(_, y)| -(y * s));
    let dy = d.map(|(x, _)| x * s);
    // The fill's bias: −1 on an edge neither top (`d.y < 0`) nor left
    // (`d.y = 0`, `d.x > 0`), the sign of `4096·d.y − d.x` (exact, and
    // lexicographic, as `|d.x| ≤` [`WIDE`]).
    let bias = d.map(|(x, y)| Vec4::select((y * 4096.0 - x).cmplt(Vec4::ZERO), Vec4::ZERO, Vec4::NEG_ONE));
    // Only as many columns and rows as the four's tested boxes have.
    // (Integers 1 to 8 where tested, 0 elsewhere: their `i32` by the
    // magic sum, without `as usize`'s saturation.)
    let widest = |n: Vec4| int(Vec4::select(tested, n, Vec4::ZERO).max_element()) as usize;
    let (cols, rows) = (widest(nx).min(MOST), widest(ny).min(MOST));
    let row = [t.to_0 + bias[0], t.to_1 + bias[1], t.to_2 + bias[2]];
    // A centre past a lane's own box (the four's widest box is scanned)
    // is past the triangle's corners, outside it, so its edge test fails
    // — unless the box was cut at the grid's last column or row: only
    // then are the box's bounds tested too.
    let cut = tested & (v.cols.last.cmpge(grid.0) | v.rows.last.cmpge(grid.1));
    let scan = Scan {
        row,
        dx,
        dy,
        size: (nx, ny),
        tested,
    };
    let (masks, count) = match cut.any() {
        true => scan.run::<true>(cols, rows),
        false => scan.run::<false>(cols, rows),
    };
    // Lanes not tested here hold nothing.
    let masks = masks.map(|m| Vec4::select(tested, m, Vec4::ZERO));
    let count = Vec4::select(tested, count, Vec4::ZERO);
    let none = ((masks[0] + masks[1]) + (masks[2] + masks[3])).cmpeq(Vec4::ZERO);
    // Slivers are left to their spans (`fragment::write_box`): a weight
    // `E/A` that could pass `STEADY` within seven columns and rows of the
    // first centre, estimated in `f32` (NaN fails).
    let inv_a = Vec4::ONE / (-t.area);
    let most = |e: Vec4, dx: Vec4, dy: Vec4| (e.abs() + (dx.abs() + dy.abs()) * 7.0) * inv_a;
    let steady = most(t.to_0, dx[0], dy[0])
        .max(most(t.to_1, dx[1], dy[1]))
        .max(most(t.to_2, dx[2], dy[2]))
        .cmple(Vec4::splat(STEADY));
    let count = Vec4::select(steady, count, Vec4::ZERO);
    // The record's edges in its order (opposite corners 0, 1, 2: `to_1`,
    // `to_2`, `to_0`), and their weights' steps; `+ 0` makes a zero
    // positive, as the exact path's integer zero converts (a difference
    // here may give −0).
    let (dx, dy) = ([dx[1], dx[2], dx[0]], [dy[1], dy[2], dy[0]]);
    let inv_area = (-t.area).to_array().map(|a| 1.0 / f64::from(a));
    let weight = |d: Vec4| {
        let d = (d + Vec4::ZERO).to_array();
        std::array::from_fn(|l| super::weight(d[l], inv_area[l]))
    };
    Found {
        missed: (tested & none).bitmask(),
        covered: (tested & !none).bitmask(),
        four: BoxFour {
            lanes: [
                x0, y0, t.to_1, t.to_2, t.to_0, masks[0], masks[1], masks[2], masks[3], count,
            ]
            .map(|v| v.to_array()),
            steps: [
                dx[0].to_array(),
                dx[1].to_array(),
                dx[2].to_array(),
                dy[0].to_array(),
                dy[1].to_array(),
                dy[2].to_array(),
                weight(dx[0]),
                weight(dx[1]),
                weight(dx[2]),
            ],
            inv_area,
        },
    }
}

/// The centres of four boxes, scanned from their first: each lane's
/// edge values there (biased by the top-left rule) and their steps per
/// column and row, the boxes' columns and rows, which lanes are tested.
struct Scan {
    row: [Vec4; 3],
    dx: [Vec4; 3],
    dy: [Vec4; 3],
    size: (Vec4, Vec4),
    tested: BVec4A,
}

impl Scan {
    /// The covered centres of `cols × rows` (the widest box's), as masks of
    /// two rows a lane (bit `8·(row mod 2) + column`), and how many:
    /// with `BOUNDS`, only those inside each lane's box, of tested lanes.
    #[inline(always)]
    fn run<const BOUNDS: bool>(&self, cols: usize, rows: usize) -> ([Vec4; MOST / 2], Vec4) {
        let (dx, dy) = (self.dx, self.dy);
        let (nx, ny) = self.size;
        let mut masks = [Vec4::ZERO; MOST / 2];
        let mut count = Vec4::ZERO;
        let mut row = self.row;
        // The row and column as floats, counted up (exact).
        let mut rf = Vec4::ZERO;
        for r in 0..rows {
            let in_row = self.tested & rf.cmplt(ny);
            rf += Vec4::ONE;
            let mut e = row;
            // The centre's bit, `2^(8·(r mod 2) + c)`, doubled a column
            // (exact).
            let mut bit = Vec4::splat(if r % 2 == 0 { 1.0 } else { 256.0 });
            let mut cf = Vec4::ZERO;
            for _ in 0..cols {
                let mut inside: BVec4A = e[0].min(e[1]).min(e[2]).cmpge(Vec4::ZERO);
                if BOUNDS {
                    inside &= in_row & cf.cmplt(nx);
                    cf += Vec4::ONE;
                }
                masks[r / 2] += Vec4::select(inside, bit, Vec4::ZERO);
                bit += bit;
                count += Vec4::select(inside, Vec4::ONE, Vec4::ZERO);
                e = [e[0] + dx[0], e[1] + dx[1], e[2] + dx[2]];
            }
            row = [row[0] + dy[0], row[1] + dy[1], row[2] + dy[2]];
        }
        (masks, count)
    }
}

/// Integers under 2²² (the masks under 2¹⁶): their `i32` by the bits of
/// their sum with 1.5·2²³.
#[inline(always)]
fn int(v: f32) -> i32 {
    from_magic_sum(v + ROUND_MAGIC)
}

/// [`weight`] of three edge values, `+ 0` making a zero positive, as the
/// exact path's integer zero converts: `f32` products and differences of
/// these integers may give −0 (for the spans only where the record's
/// edge value is −0 and both steps' products are −0, a case no test
/// constructs: kept as the rule, where `cover`'s, on the steps, is
/// tested).
#[inline(always)]
fn weights(e: Vec3A, inv_area: f64) -> Vec3A {
    let e = e + Vec3A::ZERO;
    Vec3A::new(
        weight(e.x, inv_area),
        weight(e.y, inv_area),
        weight(e.z, inv_area),
    )
}

impl BoxFour {
    /// Lane `l`'s covered centres: row r's columns at bits 8r.
    #[inline(always)]
    fn mask(&self, l: usize) -> u64 {
        [5, 6, 7, 8].iter().enumerate().fold(0u64, |m, (k, &at)| {
            m | u64::from(int(self.lanes[at][l]) as u32) << (16 * k)
        })
    }

    /// How many centres lane `l` covers for the plane writer (none for a
    /// sliver): an integer under 2⁷, exact.
    #[inline(always)]
    fn count(&self, l: usize) -> f32 {
        self.lanes[9][l]
    }

    /// Lane `l`'s box for the plane writer.
    #[inline(always)]
    fn plane(&self, l: usize) -> PlaneBox {
        let v = |k: usize| self.lanes[k][l];
        let st = |k: usize| self.steps[k][l];
        let inv_area = self.inv_area[l];
        PlaneBox {
            x0: int(v(0)) as u32,
            y0: int(v(1)) as u32,
            b0: weights(Vec3A::new(v(2), v(3), v(4)), inv_area),
            bx: Vec3A::new(st(6), st(7), st(8)),
            by: weights(Vec3A::new(st(3), st(4), st(5)), inv_area),
            mask: self.mask(l),
            count: self.count(l) as u32,
        }
    }
}

/// The covered box of triangle `tri` (corners in `xy`) on a `width ×
/// height` grid, as [`triage_boxes`] covers it in a four, when it covers
/// some centre of a box it tests: what the fill one triangle at a time
/// reads, so that a triangle is drawn from the same planes whichever
/// path reaches it.
#[must_use]
pub fn plane_box(xy: &Lanes, tri: [u32; 3], (width, height): (u32, u32)) -> Option<PlaneBox> {
    let mask = xy.mask();
    let p = corners(&[tri; 4], &xy.xy[..=mask], mask);
    let grid = last_centres(width, height);
    let v = classify(&p, grid);
    if v.open.bitmask() & 1 == 0 {
        return None;
    }
    let b = cover(&p, &v, grid);
    (b.covered & 1 == 1 && b.four.count(0) >= PLANES_FROM as f32).then(|| b.four.plane(0))
}

impl Boxes {
    /// How many centres the box in lane `l` of four `g` covers, for the
    /// plane writer: none where the triangle is a sliver (its weights
    /// could pass `fragment::STEADY` within seven columns and rows of the
    /// box's first centre: drawn from its spans).
    #[must_use]
    #[inline(always)]
    pub fn count(&self, g: usize, l: usize) -> f32 {
        self.of(g).count(l & 3)
    }

    /// The covered box in lane `l` of four `g`, for the plane writer
    /// (`fragment::write_box`).
    #[must_use]
    #[inline(always)]
    pub fn plane(&self, g: usize, l: usize) -> PlaneBox {
        self.of(g).plane(l & 3)
    }

    /// The spans of the covered box in lane `l` of four `g`, pushed in
    /// order: the exact fill's, bit for bit (its weights of the edge values at each span's
    /// first sample, its steps per column).
    #[inline(always)]
    pub fn spans(&self, g: usize, l: usize, mut push: impl FnMut(Span)) {
        let (four, l) = (self.of(g), l & 3);
        let [x0, y0, e0, e1, e2] = [0, 1, 2, 3, 4].map(|k| four.lanes[k][l]);
        let mut mask = four.mask(l);
        let (x0, y0) = (int(x0), int(y0));
        // The steps of the edges opposite corners 0, 1 and 2 (see
        // [`cover`]), integers under 2²², exact, and of the weights.
        let st = |k: usize| four.steps[k][l];
        let (dx, dy) = (Vec3A::new(st(0), st(1), st(2)), Vec3A::new(st(3), st(4), st(5)));
        let dbary = Vec3A::new(st(6), st(7), st(8));
        let inv_area = four.inv_area[l];
        let w = |e: Vec3A| weights(e, inv_area);
        let e = Vec3A::new(e0, e1, e2);
        while mask != 0 {
            let b = mask.trailing_zeros();
            let (r, c) = (b / 8, b % 8);
            let bits = (mask >> (8 * r)) as u32 & 255;
            mask &= !(255 << (8 * r));
            // The edge values at the span's first centre, in `f32` and
            // exact: `e + c·dx` is an edge value of a centre of the box,
            // an integer under 2²⁴ (|E| ≤ 2·2048²), and `c·dx`, `r·dy`
            // are multiples of 256 under 2²² (7·256·2048).
            let at = (e + dx * c as f32) + dy * r as f32;
            push(Span {
                y: (y0 + r as i32) as u32,
                x0: (x0 + c as i32) as u32,
                len: (bits >> c).trailing_ones(),
                bary: w(at),
                dbary,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::exact::{self, lcg};
    use glam::I64Vec2;

    /// A span: row, first column, length, weights and steps as bits.
    type Bits = (u32, u32, u32, [u32; 6]);

    /// The exact fill's spans of `p` on a `w × h` grid.
    fn fill(p: [I64Vec2; 3], w: u32, h: u32) -> Vec<Bits> {
        let mut out = Vec::new();
        exact::fill_fixed(p, w, h, |s| out.push(bits(s)));
        out
    }

    fn bits(s: &Span) -> Bits {
        let (b, d) = (s.bary.to_array(), s.dbary.to_array());
        (
            s.y,
            s.x0,
            s.len,
            [b[0], b[1], b[2], d[0], d[1], d[2]].map(f32::to_bits),
        )
    }

    /// Triage lanes for fixed-point points, padded with NaN to a power
    /// of two.
    fn lanes(pts: &[I64Vec2]) -> Lanes {
        let mut xy = Lanes {
            xy: pts.iter().map(|p| [p.x as f32, p.y as f32]).collect(),
        };
        xy.xy.resize(pts.len().next_power_of_two(), [f32::NAN; 2]);
        xy
    }

    /// Triage `pts` as one run of triangles (three corners each) with
    /// boxes covered: per triangle, `None` if passed on to the exact
    /// path, else the spans found (empty for a settled one), with the
    /// counts.
    fn boxed(pts: &[I64Vec2], w: u32, h: u32) -> (Vec<Option<Vec<Bits>>>, Triaged) {
        let xy = lanes(pts);
        let n = pts.len() as u32 / 3;
        let tris: Vec<[u32; 3]> = (0..n).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
        // Stale masks, as a reused buffer holds (the tail's grown as 0):
        // every four's is written.
        let (mut rest, mut boxes) = (vec![0xff; tris.len() / 4], Boxes::default());
        let got = triage_boxes(&xy, &tris, (w, h), &mut rest, &mut boxes);
        assert_eq!(got.groups, tris.len().div_ceil(4));
        let out = (0..tris.len())
            .map(|t| {
                let (g, l) = (t / 4, t % 4);
                match (rest[g] >> l & 1, rest[g] >> (l + 4) & 1) {
                    (1, _) => None,
                    (_, 1) => {
                        let mut spans = Vec::new();
                        boxes.spans(g, l, |s| spans.push(bits(&s)));
                        Some(spans)
                    }
                    _ => Some(Vec::new()),
                }
            })
            .collect();
        (out, got)
    }

    #[test]
    fn slivers_are_left_to_their_spans() {
        // A triangle along row 0 (its centres at y = 128), eight samples
        // long, from y = 127 up to an apex `h` units above: its weight of
        // the apex changes by 256·2048/(2048·h) a row, and seven rows of
        // that pass `STEADY` below h = 15. The box test covers it either
        // way; the planes take only the fat one.
        let tri = |h: i64| {
            [
                I64Vec2::new(0, 127),
                I64Vec2::new(1024, 127 + h),
                I64Vec2::new(2048, 127),
            ]
        };
        let planes = |h: i64| {
            // Four of it: a run's last one to three are passed on as they are.
            let pts: Vec<I64Vec2> = (0..4).flat_map(|_| tri(h)).collect();
            let xy = lanes(&pts);
            let (spans, _) = boxed(&pts, 16, 4);
            let covered: u32 = spans[0]
                .as_ref()
                .expect("covered in the box")
                .iter()
                .map(|s| s.2)
                .sum();
            (covered, plane_box(&xy, [0, 1, 2], (16, 4)))
        };
        let (n, fat) = planes(200);
        let fat = fat.expect("a plane");
        assert!(
            n >= 3 && fat.count == n && fat.mask.count_ones() == n,
            "{n} {fat:?}"
        );
        for h in [10, 14] {
            let (n, sliver) = planes(h);
            assert!(n >= 3 && sliver.is_none(), "{h}: {n} {sliver:?}");
        }
        let (n, edge) = planes(16);
        assert!(n >= 3 && edge.is_some(), "{n}");
    }

    /// Runs of three fours and two more triangles on a `w × h` grid (corners
    /// around and across it), each covered box's spans compared with the
    /// exact fill's: how many settled, drawn, their spans, drawn on the
    /// lattice of quarter samples, passed on.
    fn against_the_fill(seed: u64, (w, h): (u32, u32), rounds: usize) -> [usize; 5] {
        let mut next = lcg(seed);
        let (mut settled, mut drawn, mut spans, mut ties, mut passed) = (0, 0, 0, 0, 0);
        // Each four's record found by its index, the last two passed on.
        for round in 0..rounds {
            // Corners anywhere, or on a lattice of quarter samples around
            // the centres (edges through centres: the top-left rule).
            let base = I64Vec2::new(next((w as i64 + 2) * 256) - 256, next((h as i64 + 2) * 256) - 256);
            let reach = [300, 700, 1100, 2200, 3000][next(5) as usize];
            let pts: Vec<I64Vec2> = (0..42)
                .map(|_| match round % 2 {
                    0 => base + I64Vec2::new(next(reach) - reach / 2, next(reach) - reach / 2),
                    _ => (base / 256) * 256 + 128 + I64Vec2::new(next(29) - 14, next(29) - 14) * 64,
                })
                .collect();
            let (got, counts) = boxed(&pts, w, h);
            assert!(
                got[12..].iter().all(Option::is_none),
                "the run's last two are passed on"
            );
            let (mut culled, mut empty) = (0, 0);
            for (t, found) in got.into_iter().enumerate() {
                let p = [0, 1, 2].map(|k| pts[3 * t + k]);
                let Some(found) = found else {
                    passed += 1;
                    continue;
                };
                // Decided here: culled as the exact test culls, or drawn
                // (or settled) as the fill draws it.
                if !crate::cull::visible_fixed(p[0], p[1], p[2]) {
                    assert!(found.is_empty());
                    culled += 1;
                    continue;
                }
                let want = fill(p, w, h);
                assert_eq!(found, want, "{p:?} lane {t} of {pts:?}");
                settled += usize::from(want.is_empty());
                empty += u64::from(want.is_empty());
                drawn += usize::from(!want.is_empty());
                spans += want.len();
                ties += usize::from(round % 2 == 1 && !want.is_empty());
            }
            assert_eq!((counts.culled, counts.empty), (culled, empty), "{pts:?}");
        }
        [settled, drawn, spans, ties, passed]
    }

    #[test]
    fn covered_boxes_give_the_fills_spans_bit_for_bit() {
        let [settled, drawn, spans, ties, passed] = against_the_fill(0x2545_f491_4f6c_dd1d, (14, 11), 2000);
        assert!(
            settled > 2000 && drawn > 4000 && spans > drawn + 1000 && ties > 1500 && passed > 4000,
            "{settled} settled, {drawn} drawn in {spans} spans, {ties} on the lattice, {passed} passed on"
        );
    }

    /// The same on grids of one sample up to odd and long ones, where most
    /// boxes are cut at the grid's last column or row (the scan then tests
    /// the boxes' bounds) or lie past it.
    #[test]
    fn covered_boxes_on_small_and_odd_grids_give_the_fills_spans() {
        let grids = [(1, 1), (2, 1), (1, 3), (3, 2), (9, 7), (40, 1), (1, 40), (8, 8)];
        for (k, grid) in grids.into_iter().enumerate() {
            let [_, drawn, ..] = against_the_fill(0x9e37_79b9 ^ k as u64, grid, 400);
            assert!(drawn > 50, "{grid:?}: {drawn} drawn");
        }
    }

    /// The largest triangles a box takes (legs of up to 2047 units, eight
    /// samples less one unit, in every orientation and winding, from
    /// corners anywhere in a sample): their edge values reach 2²² and
    /// their spans start up to seven columns and rows into the box, where
    /// the span's `f32` edge values must still be exact. The fill's spans,
    /// weights bit for bit.
    #[test]
    fn the_largest_boxes_give_the_fills_weights_bit_for_bit() {
        let mut next = lcg(0x7e11_90ab_3c5d_2f08);
        let (w, h) = (24u32, 24u32);
        let (mut drawn, mut far) = (0, 0);
        for _ in 0..400 {
            let mut pts = Vec::new();
            for k in 0..14 {
                let base = I64Vec2::new(256 * 8 + next(256), 256 * 8 + next(256));
                let (a, b) = (2047 - next(8), 2047 - next(8));
                let (sx, sy) = (1 - 2 * (k & 1), 1 - (k & 2));
                let legs = [I64Vec2::new(sx * a, 0), I64Vec2::new(0, sy * b)];
                let (u, v) = match k % 8 < 4 {
                    true => (legs[0], legs[1]),
                    false => (legs[1], legs[0]),
                };
                pts.extend([base, base + u, base + v]);
            }
            let (got, _) = boxed(&pts, w, h);
            for (t, found) in got.into_iter().enumerate() {
                let p = [0, 1, 2].map(|k| pts[3 * t + k]);
                let Some(found) = found.filter(|f| !f.is_empty()) else {
                    continue;
                };
                assert_eq!(found, fill(p, w, h), "{p:?}");
                drawn += 1;
                let least = p.iter().map(|c| (c.x.min(c.y) + 127) / 256).min().unwrap_or(0);
                far += found.iter().filter(|s| s.0.max(s.1) >= least as u32 + 6).count();
            }
        }
        assert!(
            drawn > 1000 && far > 1000,
            "{drawn} drawn, {far} spans far into their box"
        );
    }

    /// The top-left key `4096·d.y − d.x` where it is closest to a tie:
    /// edges `d = (±2048, ±1)`, the widest a box here allows, from a
    /// corner `c` on a sample centre (the only centre such an edge passes
    /// through: its other end is a unit off one). For `d = (−2048, −1)`, a
    /// top edge, a key of `2048·d.y − d.x` would be 0 and give the bias of
    /// an edge neither top nor left, and `c`'s coverage would flip.
    #[test]
    fn the_top_left_key_holds_on_the_widest_shallow_edges() {
        let mut next = lcg(0x9e37_79b9_7f4a_7c15);
        let (w, h) = (12u32, 12u32);
        let (mut on_centre, mut compared) = (0, 0);
        for round in 0..4000 {
            let c = I64Vec2::new(256 * (2 + next(6)) + 128, 256 * (2 + next(6)) + 128);
            let d = match round % 4 {
                0 => I64Vec2::new(2048, 1),
                1 => I64Vec2::new(-2048, -1),
                2 => I64Vec2::new(2048, -1),
                _ => I64Vec2::new(-2048, 1),
            };
            let third = c + I64Vec2::new(next(2049) - 1024, next(2049) - 1024);
            let pts = [c, c + d, third, c + d, c, third];
            let pts: Vec<I64Vec2> = pts.iter().chain(&pts).copied().collect();
            let (got, _) = boxed(&pts, w, h);
            for (t, found) in got.into_iter().enumerate() {
                let p = [0, 1, 2].map(|k| pts[3 * t + k]);
                let Some(found) = found else {
                    continue;
                };
                if !crate::cull::visible_fixed(p[0], p[1], p[2]) {
                    continue;
                }
                let want = fill(p, w, h);
                assert_eq!(found, want, "{p:?}");
                compared += 1;
                let (cx, cy) = (((c.x - 128) / 256) as u32, ((c.y - 128) / 256) as u32);
                on_centre += usize::from(want.iter().any(|s| s.0 == cy && s.1 <= cx && cx < s.1 + s.2));
            }
        }
        assert!(
            compared > 3000 && on_centre > 300,
            "{compared} compared, {on_centre} with the corner's centre covered"
        );
    }
}
