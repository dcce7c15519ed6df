//! Deferred Phong for one-sample triangles (and those of one sample a
//! row, and the one-sample spans of any other, where they are not drawn
//! from planes, `plane.rs`: three samples or more in a box triage
//! covers): queue the samples, light the queue four at a time at the end
//! of the object.
//!
//! Input: a triangle, its corners' [`Projected`] and its covered samples.
//! It qualifies when its object is smooth, lit in its rigid frame under
//! the geometry `NONE` or `VIEW` (no per-sample light), and every normal
//! of its mesh is non-zero. Each of its queued samples must be the first
//! of its span: the one sample the pretest found, the only one of its
//! row, or a span of one sample beside longer ones
//! ([`write_spans_queueing`](super::write_spans_queueing)). There the
//! span writer's values are the sample's own (see [`defer_one`]).
//!
//! Output: [`defer_one`] writes each sample's depth and pushes a
//! [`Deferred`] entry to the target's queue: the sample's perspective
//! weights and the triangle. At the end of the object, [`resolve`] reads
//! the corners ([`Corners`]) of every live entry (no later write at its
//! sample). It computes the normal and the vector to the eye exactly as
//! `write_one` does for the Phong shader, and lights them in the lanes of
//! `quad.rs`. Those give the one-sample shader's colour bit for bit, so
//! the frames do not change.
//!
//! Cost (the sphere at 160×96): ~200 instructions per queued triangle
//! and ~130 per entry in the resolve, against ~420 for a one-sample
//! triangle shaded at once; 32 bytes per queued sample. Counters count
//! the evaluations as they happen, once per live entry (see
//! [`Counters`]).
//!
//! Why. On a dense mesh at terminal sizes most drawn triangles cover one
//! sample, and shading that sample on its own — a shader set up for the
//! triangle, its lighting three lanes wide — cost about 420 instructions.
//! Queued, the triangle costs its depth and a 32-byte push, and the
//! lighting runs in full lanes, four queued samples at a time; a sample a
//! later triangle hides is never lit, and its corners are read only when
//! a live entry shares its four. Reading them at the resolve, four
//! entries at a time, lets their cache misses (the mesh's attributes are
//! read nowhere else in the frame) overlap, where the writer waited for
//! each.
//!
//! A span of two or more samples is shaded at once (`write_spans`, in
//! lanes): a sample past a span's first is stepped from it (queued as it
//! is, its colour would round differently), and queueing each of their
//! samples costs more than shading it (tried: PERFORMANCE.md, "deferring
//! every sample"). A span of one sample of such a triangle is queued:
//! shaded at once it would be lit alone, its square roots and divisions
//! one after another, where the resolve lights four side by side (the
//! sphere at 640×480 −0.9% instructions and ~3–6% CPU time).

use glam::Vec3A;

use super::{
    Counters, Lanes3, Phong, PhongConst, Projected, SampleShader, SpanCounts, face_normal, geometry, lin,
    one_fragment, phong, quad,
};
use crate::raster::Span;
use crate::target::{Deferred, Target};

/// A triangle's corners as the resolve interpolates them, in the frame
/// its object is lit in.
#[derive(Clone, Copy, Debug)]
pub struct Corners {
    /// Unit normals.
    pub normals: [Vec3A; 3],
    /// Positions (read under `geometry::VIEW`, and for the face normal).
    pub world: [Vec3A; 3],
}

/// A covered sample `s` of a triangle (vertex indices `tri`) that is the
/// first of its span — the triangle's only one, or the only one of its
/// row — depth-tested and queued: as `write_one` (or `write_spans` at
/// step 0), with the normal, the vector to the eye and the colour left to
/// [`resolve`]. Only the corners' projections are read here.
///
/// Why step 0 is the sample's own value: the span writers' depth is
/// `(b₀ + δ·0)·z` and their `Σq` is `Σq₀ + Σδq·0`; the exact
/// rasterizer's weights are never −0 (its area is made positive and a
/// covered sample's edge values are ≥ 0) and `Σq > 0` at a covered
/// sample, so adding `±0` changes neither. Their numerators `n₀ + δn·0`
/// can differ from `Σ qᵢ·nᵢ` only in the sign of a zero, which no colour
/// shows (the saturation turns −0 into +0).
#[inline(always)]
pub fn defer_one<const DEPTH: bool>(
    t: &mut Target,
    s: &Span,
    proj: &[Projected; 3],
    tri: [u32; 3],
) -> SpanCounts {
    defer_one_in::<DEPTH, true>(t, s, proj, tri)
}

/// [`defer_one`], the sample marked dirty with `MARK` only: without it,
/// the caller marks a rectangle holding it before the frame is blitted
/// (the tiny clusters' walk, once for all its hits: a mark is four loads,
/// compares and stores).
#[inline(always)]
pub fn defer_one_in<const DEPTH: bool, const MARK: bool>(
    t: &mut Target,
    s: &Span,
    proj: &[Projected; 3],
    tri: [u32; 3],
) -> SpanCounts {
    let (i, mut n) = one_fragment::<MARK>(t, s);
    let depth = s.bary.dot(Vec3A::new(proj[0].z, proj[1].z, proj[2].z));
    if DEPTH && depth >= t.depth[i] {
        return n;
    }
    // The Phong shader's span state at q0 (the span writers add their
    // steps times 0, which can change only the sign of a zero, never a
    // colour: see above).
    let inv_w = Vec3A::new(proj[0].inv_w, proj[1].inv_w, proj[2].inv_w);
    // The push last: its growth path is a call, after which every array's
    // pointer and length would be loaded and checked again.
    t.covered[i] = false;
    if DEPTH {
        t.depth[i] = depth;
    }
    t.gbuf.queue.push(Deferred {
        q: s.bary * inv_w,
        tri,
        at: i as u32,
    });
    n.shaded = 1;
    n
}

/// Light every queued entry that is still live — the last deferred write
/// at its sample, and no immediate write since (which sets `covered` and
/// keeps its colour) — under the object's constants `c`, and empty the
/// queue. `corners` gives a triangle's [`Corners`] (its normals before
/// the object's `sign`, applied to their interpolation): read here, for each
/// four entries with one live, all four at once (their cache misses
/// overlap; a dead entry's corners are read but unused). The
/// face normal stands in only where an interpolated normal has no
/// direction (the immediate shader's fallback).
///
/// Liveness from `covered` alone, the queue walked from its end: a
/// deferred write clears its sample's `covered` and an immediate one sets
/// it, so the last entry at a sample finds it clear exactly when no
/// immediate write came after it; taking it sets `covered`, so every
/// earlier entry there finds it set. (No per-sample index of the last
/// entry is kept or checked: 4 bytes a sample, and a store per deferred
/// write, fewer.)
pub fn resolve<const D: bool, const S: bool, const G: u8>(
    t: &mut Target,
    c: &PhongConst,
    sign: f32,
    corners: impl Fn([u32; 3]) -> Corners,
    counters: &mut Counters,
) {
    let mut queue = std::mem::take(&mut t.gbuf.queue);
    // Whole fours: the last one padded with copies of the last entry. Walked
    // back, the last copy stands for it (the same sample, weights and
    // triangle: the same colour, counted once) and the others find its
    // sample taken.
    if let Some(&last) = queue.last() {
        while !queue.len().is_multiple_of(4) {
            queue.push(last);
        }
    }
    // The per-sample arrays cut to one length, so that an entry's index
    // is checked against it once, not once per array.
    let n = t.covered.len();
    let (covered, color) = (&mut t.covered[..n], &mut t.color[..n]);
    let mut done = 0u64;
    for four in queue.chunks_exact(4).rev() {
        let mut live = 0u32;
        for (j, d) in four.iter().enumerate().rev() {
            let at = d.at as usize;
            live |= u32::from(!covered[at]) << j;
            covered[at] = true;
        }
        if live == 0 {
            continue;
        }
        let d = four;
        let k: [Corners; 4] = std::array::from_fn(|j| corners(d[j].tri));
        // The numerators as the sample loop has them: `Σ qᵢ·nᵢ`, and the
        // vector to the eye `e·Σq − Σ qᵢ·pᵢ`.
        let n: [Vec3A; 4] = std::array::from_fn(|j| lin(&k[j].normals, d[j].q));
        let n = match sign == 1.0 {
            true => n,
            false => n.map(|n| n * sign),
        };
        let e: [Vec3A; 4] = std::array::from_fn(|j| match G {
            geometry::VIEW => phong::to_eye(c.eye_pos, d[j].q.element_sum(), lin(&k[j].world, d[j].q)),
            _ => Vec3A::ZERO,
        });
        let (unit, ok) = Lanes3::from_vectors(n).unit();
        let normal = match ok.bitmask() & live == live {
            true => unit,
            false => {
                let f = std::array::from_fn(|j| match live >> j & 1 {
                    1 => face_normal(&k[j].world),
                    _ => Vec3A::ZERO,
                });
                unit.select(ok, Lanes3::from_vectors(f))
            }
        };
        let col = quad::smooth_lanes::<D, S, G>(c, normal, Lanes3::from_vectors(e));
        for (j, d) in d.iter().enumerate().filter(|(j, _)| live >> j & 1 == 1) {
            color[d.at as usize] = col.lane(j);
        }
        done += u64::from(live.count_ones());
    }
    // The allocation is kept for the next object.
    t.gbuf.queue = queue;
    t.gbuf.queue.clear();
    let counts = Phong::<D, S, true, G>::new(c, [Vec3A::ZERO; 3], Vec3A::ZERO, [Vec3A::ZERO; 3]);
    counts.count(counters, done);
}

#[cfg(test)]
mod tests {
    use super::super::phong::tests::{lighting, view_const};
    use super::super::{write_one, write_spans, write_spans_queueing};
    use super::*;
    use crate::shade::Lighting;

    /// Random values in [−1, 1).
    fn uniform(seed: u64) -> impl FnMut() -> f32 {
        let mut next = crate::raster::exact::lcg(seed);
        move || next(1 << 20) as f32 / (1 << 19) as f32 - 1.0
    }

    /// `a` (written at once) and `b` (queued, then resolved) hold the same
    /// colours and depths bit for bit, the same coverage, counts and
    /// dirty rectangle.
    fn same_samples((a, ca): (&Target, &Counters), (b, cb): (&Target, &Counters), what: &str) {
        let bits = |t: &Target| {
            let c = t.color.iter().flat_map(|c| c.to_array().map(f32::to_bits));
            let d = t.depth.iter().map(|d| d.to_bits());
            (c.collect::<Vec<_>>(), d.collect::<Vec<_>>())
        };
        assert_eq!(bits(a), bits(b), "{what}");
        assert_eq!((&a.covered, ca), (&b.covered, cb), "{what}");
        assert_eq!(a.dirty(), b.dirty(), "{what}");
    }

    /// Every variant that defers, over random one-sample triangles — a
    /// third with opposed corner normals, so that some interpolate to
    /// zero (the face fallback), some with `Σq ≤ 0` (V from the eye) — at
    /// each of four samples: queued and lit by [`resolve`], the colour,
    /// depth and coverage `write_one` gives with the Phong shader, bit for
    /// bit, and the same counts.
    #[test]
    fn a_queued_sample_gets_the_immediate_colour_bit_for_bit() {
        fn check<const D: bool, const S: bool, const G: u8>(k: &Lighting, fallbacks: &mut usize) {
            let l = Vec3A::new(0.2, 0.3, 1.0).normalize();
            let mut c = view_const(k, l);
            c.per_sample_v = G == geometry::VIEW;
            c.v = Vec3A::new(0.1, -0.2, 1.0).normalize();
            let c = c.with_lanes();
            let world = [Vec3A::ZERO, Vec3A::new(1.0, 0.0, 0.5), Vec3A::Y];
            let mut f = uniform(0x51_7cc1_b727_220a ^ u64::from(G) << 3 ^ u64::from(D) << 5);
            for case in 0..2_000 {
                let normals = match case % 3 {
                    0 => [Vec3A::Z, -Vec3A::Z, Vec3A::X],
                    _ => [(); 3].map(|_| Vec3A::new(f(), f(), f()).normalize_or(Vec3A::Z)),
                };
                // Equal 1/w for the opposed normals: they cancel exactly.
                let w = f() * 0.5 + 0.6;
                let proj = [(); 3].map(|_| Projected {
                    screen: glam::Vec2::ZERO,
                    z: f() * 0.5 + 0.5,
                    inv_w: if case % 3 == 0 { w } else { f() * 0.5 + 0.6 },
                });
                let bary = match case % 3 {
                    0 => Vec3A::new(0.5, 0.5, 0.0),
                    _ => Vec3A::new(f(), f(), f()),
                };
                let span = Span {
                    y: (case % 2) as u32,
                    x0: (case % 4 / 2) as u32,
                    len: 1,
                    bary,
                    dbary: Vec3A::new(f(), f(), f()) * 0.2,
                };
                let (mut a, mut b) = (Target::new(2, 2).unwrap(), Target::new(2, 2).unwrap());
                // Every fourth case mirrored: the immediate shader gets the
                // normals negated, the resolve the sign.
                let sign = if case % 4 == 3 { -1.0 } else { 1.0 };
                let signed = normals.map(|n| n * sign);
                let shader = Phong::<D, S, true, G>::new(&c, signed, Vec3A::ZERO, world);
                let (mut ca, mut cb) = (Counters::default(), Counters::default());
                write_one::<_, true>(&mut a, &span, &proj, &shader).record(&shader, true, &mut ca);
                let corners = Corners { normals, world };
                defer_one::<true>(&mut b, &span, &proj, [0, 1, 2]).record_work(true, &mut cb);
                resolve::<D, S, G>(&mut b, &c, sign, |_| corners, &mut cb);
                let bits = |t: &Target| {
                    let c = t.color.iter().flat_map(|c| c.to_array().map(f32::to_bits));
                    (
                        c.collect::<Vec<_>>(),
                        t.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
                    )
                };
                assert_eq!(bits(&a), bits(&b), "case {case}: {normals:?} {span:?}");
                assert_eq!((a.covered, &ca), (b.covered, &cb), "case {case}");
                let q = span.bary * Vec3A::new(proj[0].inv_w, proj[1].inv_w, proj[2].inv_w);
                *fallbacks += usize::from(lin(&normals, q) == Vec3A::ZERO);
            }
        }
        let mut k = lighting();
        let mut fallbacks = 0;
        for shininess in [8.0, 7.5] {
            k.shininess = shininess;
            k.specular_cut = crate::shade::specular_cut(shininess);
            k.shininess_int = crate::shade::whole_power(shininess);
            check::<true, true, { geometry::VIEW }>(&k, &mut fallbacks);
            check::<true, false, { geometry::VIEW }>(&k, &mut fallbacks);
            check::<false, true, { geometry::VIEW }>(&k, &mut fallbacks);
            check::<true, true, { geometry::NONE }>(&k, &mut fallbacks);
            check::<false, true, { geometry::NONE }>(&k, &mut fallbacks);
        }
        // The opposed normals' midpoint: the face normal stood in.
        assert!(fallbacks >= 10 * 600, "{fallbacks}");
    }

    /// A triangle of one sample a row (`shading::DrawRows`): each sample
    /// queued and lit by [`resolve`] gets what `write_spans` gives it —
    /// colour, depth, coverage, counts — on narrow triangles and on
    /// slivers nine samples wide (the writer takes a span of one sample one
    /// sample at a time, whatever the width), over random weights
    /// (non-negative, as the rasterizer's are) and steps of either sign,
    /// which the first sample of a span multiplies by zero.
    #[test]
    fn one_sample_a_row_queued_gets_the_span_writers_colour_bit_for_bit() {
        let k = lighting();
        let l = Vec3A::new(0.2, 0.3, 1.0).normalize();
        let mut c = view_const(&k, l);
        c.per_sample_v = true;
        let world = [Vec3A::ZERO, Vec3A::new(1.0, 0.0, 0.5), Vec3A::Y];
        let mut f = uniform(0x2f1e_55a3_90bc_4d17);
        let (mut wide, mut narrow) = (0, 0);
        for case in 0..3_000 {
            let normals = [(); 3].map(|_| Vec3A::new(f(), f(), f()).normalize_or(Vec3A::Z));
            // Corner x spans 2 or 9 samples.
            let span_x = if case % 2 == 0 { 2.0 } else { 9.0 };
            let proj = [0.0, 0.5, 1.0].map(|t: f32| Projected {
                screen: glam::Vec2::new(t * span_x, t * 3.0),
                z: f() * 0.5 + 0.5,
                inv_w: f() * 0.5 + 0.6,
            });
            let rows = 2 + case % 3;
            let spans: Vec<Span> = (0..rows)
                .map(|y| Span {
                    y: y as u32,
                    x0: (f() * 4.0 + 4.0) as u32,
                    len: 1,
                    bary: Vec3A::new(f(), f(), f()).abs() * 0.5,
                    dbary: Vec3A::new(f(), f(), f()) * 0.2,
                })
                .collect();
            let shader = Phong::<true, true, true, { geometry::VIEW }>::new(&c, normals, Vec3A::ZERO, world);
            let (mut a, mut b) = (Target::new(10, 4).unwrap(), Target::new(10, 4).unwrap());
            let (mut ca, mut cb) = (Counters::default(), Counters::default());
            write_spans::<_, true>(&mut a, &spans, &proj, &shader).record(&shader, true, &mut ca);
            for s in &spans {
                defer_one::<true>(&mut b, s, &proj, [0, 1, 2]).record_work(true, &mut cb);
            }
            let corners = Corners { normals, world };
            resolve::<true, true, { geometry::VIEW }>(&mut b, &c, 1.0, |_| corners, &mut cb);
            same_samples((&a, &ca), (&b, &cb), &format!("case {case}: {spans:?}"));
            *if span_x > 6.0 { &mut wide } else { &mut narrow } += 1;
        }
        assert!(wide > 1000 && narrow > 1000);
    }

    /// A triangle of spans of one to four samples, drawn by
    /// [`write_spans_queueing`]: its spans of one sample queued (and only
    /// those: the queue's length), the others shaded at once, and after
    /// [`resolve`] every sample what `write_spans` gives it — colour,
    /// depth, coverage, counts, dirty rectangle — with a nearer sample
    /// already at some, so that a queued one fails its depth test.
    #[test]
    fn a_triangles_one_sample_spans_queued_get_the_span_writers_colour_bit_for_bit() {
        let k = lighting();
        let mut c = view_const(&k, Vec3A::new(0.2, 0.3, 1.0).normalize());
        c.per_sample_v = true;
        let world = [Vec3A::ZERO, Vec3A::new(1.0, 0.0, 0.5), Vec3A::Y];
        let mut f = uniform(0x6c3d_0e2b_a9f1_4471);
        let (mut queued, mut lanes, mut hidden) = (0, 0, 0);
        for case in 0..2_000 {
            let normals = [(); 3].map(|_| Vec3A::new(f(), f(), f()).normalize_or(Vec3A::Z));
            let proj = [0.0, 0.5, 1.0].map(|t: f32| Projected {
                screen: glam::Vec2::new(t * 6.0, t * 4.0),
                z: f() * 0.5 + 0.5,
                inv_w: f() * 0.5 + 0.6,
            });
            let dbary = Vec3A::new(f(), f(), f()) * 0.1;
            let spans: Vec<Span> = (0..2 + case % 3)
                .map(|y| Span {
                    y: y as u32,
                    x0: (f() * 2.0 + 2.0) as u32,
                    len: (f() * 2.0 + 2.0) as u32 + 1,
                    bary: Vec3A::new(f(), f(), f()).abs() * 0.5,
                    dbary,
                })
                .collect();
            let shader = Phong::<true, true, true, { geometry::VIEW }>::new(&c, normals, Vec3A::ZERO, world);
            let (mut a, mut b) = (Target::new(10, 4).unwrap(), Target::new(10, 4).unwrap());
            // A quarter of the samples hold a nearer one.
            for i in 0..40 {
                if f() < -0.5 {
                    (a.depth[i], b.depth[i]) = (0.0, 0.0);
                }
            }
            let (mut ca, mut cb) = (Counters::default(), Counters::default());
            write_spans::<_, true>(&mut a, &spans, &proj, &shader).record(&shader, true, &mut ca);
            let (n, q) = write_spans_queueing::<_, true>(&mut b, &spans, &proj, &shader, [0, 1, 2]);
            n.record(&shader, true, &mut cb);
            q.record_work(true, &mut cb);
            let ones = spans.iter().filter(|s| s.len == 1).count();
            assert_eq!(b.gbuf.queue.len() as u64, q.shaded, "case {case}");
            assert_eq!(q.fragments, ones as u64, "case {case}");
            (queued, lanes) = (queued + q.shaded, lanes + n.shaded);
            hidden += ones as u64 - q.shaded;
            let corners = Corners { normals, world };
            resolve::<true, true, { geometry::VIEW }>(&mut b, &c, 1.0, |_| corners, &mut cb);
            same_samples((&a, &ca), (&b, &cb), &format!("case {case}: {spans:?}"));
        }
        assert!(
            queued > 1000 && lanes > 1000 && hidden > 200,
            "{queued} {lanes} {hidden}"
        );
    }

    /// A sample written again after it was queued: by a nearer deferred
    /// write, only that one is lit (once); by an immediate one, its
    /// colour stays and the queued entry is not lit.
    #[test]
    fn only_the_last_write_of_a_sample_is_lit() {
        let k = lighting();
        let c = view_const(&k, Vec3A::Z);
        let world = [Vec3A::ZERO, Vec3A::X, Vec3A::Y];
        let at = |z: f32| {
            [0.0, 1.0, 2.0].map(|_| Projected {
                screen: glam::Vec2::ZERO,
                z,
                inv_w: 1.0,
            })
        };
        let span = Span {
            y: 0,
            x0: 1,
            len: 1,
            bary: Vec3A::splat(1.0 / 3.0),
            dbary: Vec3A::ZERO,
        };
        let (tilted, up) = (Vec3A::new(0.6, 0.0, 0.8), Vec3A::Z);
        // Triangle [0, 1, 2] has the tilted normals, [3, 4, 5] the upright.
        let corners = |tri: [u32; 3]| Corners {
            normals: [if tri[0] == 0 { tilted } else { up }; 3],
            world,
        };
        let lit = |n: Vec3A| {
            let mut t = Target::new(3, 1).unwrap();
            let shader = Phong::<true, true, true, { geometry::VIEW }>::new(&c, [n; 3], Vec3A::ZERO, world);
            write_one::<_, true>(&mut t, &span, &at(0.5), &shader);
            t.color[1]
        };
        assert_ne!(lit(tilted), lit(up));
        let queue = |t: &mut Target, z: f32, n: Vec3A| {
            let tri = if n == tilted { [0, 1, 2] } else { [3, 4, 5] };
            let _ = defer_one::<true>(t, &span, &at(z), tri);
        };
        // Far, then near: the near one's colour, one evaluation.
        let mut t = Target::new(3, 1).unwrap();
        let mut n = Counters::default();
        queue(&mut t, 0.7, tilted);
        queue(&mut t, 0.5, up);
        // Farther again: fails the depth test, queues nothing.
        queue(&mut t, 0.9, tilted);
        assert_eq!(t.gbuf.queue.len(), 2);
        resolve::<true, true, { geometry::VIEW }>(&mut t, &c, 1.0, corners, &mut n);
        assert_eq!((t.color[1], t.covered[1], n.illuminations), (lit(up), true, 1));
        assert!(!t.covered[0] && !t.covered[2] && t.gbuf.queue.is_empty());
        // Queued, then written at once (nearer): the immediate colour.
        let mut n = Counters::default();
        queue(&mut t, 0.4, tilted);
        let shader = Phong::<true, true, true, { geometry::VIEW }>::new(&c, [up; 3], Vec3A::ZERO, world);
        write_one::<_, true>(&mut t, &span, &at(0.3), &shader);
        resolve::<true, true, { geometry::VIEW }>(&mut t, &c, 1.0, corners, &mut n);
        assert_eq!((t.color[1], t.depth[1], n.illuminations), (lit(up), 0.3, 0));
        // Across fours, and into the padded last one: sample 1 queued far
        // (tilted), samples 0 and 2, sample 0 again, then sample 1 near
        // (upright), the fifth entry. The last entry at each sample is lit,
        // once: three evaluations, sample 1 upright. (Padded with copies
        // of the first entry, as a queue walked forward may be, the walk
        // back would take a copy of the far write at sample 1.)
        let (mut t, mut n) = (Target::new(3, 1).unwrap(), Counters::default());
        let at_x = |x: u32| Span { x0: x, ..span };
        for (x, z, normal) in [
            (1, 0.7, tilted),
            (0, 0.5, up),
            (2, 0.5, up),
            (0, 0.4, tilted),
            (1, 0.5, up),
        ] {
            let tri = if normal == tilted { [0, 1, 2] } else { [3, 4, 5] };
            let _ = defer_one::<true>(&mut t, &at_x(x), &at(z), tri);
        }
        assert_eq!(t.gbuf.queue.len(), 5);
        resolve::<true, true, { geometry::VIEW }>(&mut t, &c, 1.0, corners, &mut n);
        let lit_at = |x: usize, normal: Vec3A| {
            let mut t = Target::new(3, 1).unwrap();
            let shader =
                Phong::<true, true, true, { geometry::VIEW }>::new(&c, [normal; 3], Vec3A::ZERO, world);
            write_one::<_, true>(&mut t, &at_x(x as u32), &at(0.5), &shader);
            t.color[x]
        };
        assert_eq!(n.illuminations, 3);
        assert_eq!(t.color, [lit_at(0, tilted), lit_at(1, up), lit_at(2, up)]);
        assert!(t.covered.iter().all(|&c| c));
        // A queue of one live entry, padded to four with copies of it: lit
        // once, the copies dead.
        let (mut t, mut n) = (Target::new(3, 1).unwrap(), Counters::default());
        queue(&mut t, 0.5, tilted);
        resolve::<true, true, { geometry::VIEW }>(&mut t, &c, 1.0, corners, &mut n);
        assert_eq!(
            (t.color[1], t.covered[1], n.illuminations),
            (lit(tilted), true, 1)
        );
    }
}
