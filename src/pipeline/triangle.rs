//! One triangle off the general path: the pretest of overlays, wireframe
//! and the scanline rasterizer, and the per-triangle work every path ends
//! in — world-space corners, culling where clipping is needed, lighting
//! setup, clipping and drawing.
//!
//! Input: a mesh triangle's indices and the object's [`TriContext`].
//! Output: a culled outline for the overlay, or [`Drawn`] triangles to
//! [`Renderer::draw`]. Cost: a few dozen instructions to fetch and cull;
//! a corner transform per corner only where clipping or an overlay needs
//! it; the polygon clip only where a corner is outside a plane.

use glam::Vec3;
use glam::Vec4;

use super::shading::{Drawn, Found, TriContext, corners};
use super::{CulledView, Renderer, Stats, vertex};
use crate::clip::{self, ClipVertex};
use crate::cull;
use crate::pipeline::counters::Counters;
use crate::shade::Shading;

impl Renderer {
    /// The general per-triangle path's first step (overlays, wireframe,
    /// the scanline rasterizer; [`Self::filled_pass`] serves the rest):
    /// inside the clip volume, cull on the snapped area, recording a
    /// culled outline if one is shown. Whether the triangle goes on.
    #[inline(always)]
    pub(super) fn pretest(&mut self, ctx: &TriContext, tri: [u32; 3], stats: &mut Stats) -> bool {
        if corners(&self.codes, tri) != [0; 3] {
            return true;
        }
        let [a, b, c] = corners(&self.snapped, tri);
        if cull::visible_fixed(a.fixed(), b.fixed(), c.fixed()) {
            return true;
        }
        stats.culled += 1;
        if ctx.opts.culled != CulledView::Hidden {
            self.outline_culled(ctx, tri);
        }
        false
    }

    /// Record a culled triangle for the `--show-culled` overlay (out of
    /// line: the pretest's loop is hot, this is not).
    #[inline(never)]
    fn outline_culled(&mut self, ctx: &TriContext, tri: [u32; 3]) {
        self.overlay.add(ctx.opts.culled, ctx.clips(tri), false);
    }

    /// A triangle that may cover samples (or must be clipped, or shown as
    /// an overlay): world-space corners, culling, lighting setup, drawing.
    /// Out of line, so the pretest's loop around it stays small.
    #[inline(never)]
    pub(super) fn triangle(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        found: Found,
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let codes = corners(&self.codes, tri);
        let code = codes[0] | codes[1] | codes[2];
        if let (0, Some((draw, object, c))) = (code, ctx.object_draw()) {
            // Visible (the pretest culled on the snapped area) and inside
            // the clip volume: shade in the object's frame.
            stats.drawn += 1;
            return draw(self, ctx, object, c, tri, found, counters);
        }
        // Clip coordinates are read only by the clipper and the overlays.
        let clips = match (code, ctx.opts.culled) {
            (0, CulledView::Hidden) => [Vec4::ZERO; 3],
            _ => ctx.clips(tri),
        };
        let world = tri.map(|i| ctx.model.transform_point3(ctx.mesh.positions()[i as usize]));
        let face = (world[1] - world[0]).cross(world[2] - world[0]);
        // One decision, on the coordinates the triangle is drawn with
        // (see `cull`); the world-space rule where clipping is needed.
        let visible = code == 0 || cull::visible(ctx.view.eye, face, world[0]);
        if !visible {
            stats.culled += 1;
            self.overlay.add(ctx.opts.culled, clips, false);
            return;
        }
        self.overlay.add(ctx.opts.culled, clips, true);
        if code != 0 {
            stats.clipped += 1;
            if codes[0] & codes[1] & codes[2] != 0 {
                return; // all outside one plane
            }
        }
        // Visible implies a non-zero face normal.
        let face = face.try_normalize().unwrap_or(Vec3::Z);
        let shading = ctx.opts.shading;
        // Corner normals are read by Gouraud's lighting and Phong's
        // interpolation (through the clipper) only.
        let normal = match shading {
            Shading::Gouraud | Shading::Phong => tri.map(|i| ctx.normal(i)),
            Shading::Flat | Shading::Wireframe => [Vec3::ZERO; 3],
        };
        let mut corners = [0, 1, 2].map(|k| ClipVertex {
            clip: clips[k],
            world: world[k],
            normal: if ctx.mesh.smooth && normal[k] != Vec3::ZERO {
                normal[k]
            } else {
                face
            },
            color: Vec3::ZERO,
        });
        let flat = match shading {
            Shading::Flat => {
                let c = (world[0] + world[1] + world[2]) / 3.0;
                ctx.light_at(c, face)
            }
            Shading::Wireframe => ctx.lighting.color,
            _ => Vec3::ZERO,
        };
        if shading == Shading::Gouraud {
            for (k, c) in corners.iter_mut().enumerate() {
                c.color = if ctx.mesh.smooth && normal[k] != Vec3::ZERO {
                    let slot = &mut self.vcolor[tri[k] as usize];
                    *slot.get_or_insert_with(|| ctx.light_at(world[k], normal[k]))
                } else {
                    ctx.light_at(world[k], face)
                };
            }
        }

        if code != 0 {
            let mut poly = std::mem::take(&mut self.poly);
            if clip::clip_triangle(&corners, &mut poly, &mut self.scratch) {
                stats.drawn += 1;
                let (w, h) = (self.target.width() as f32, self.target.height() as f32);
                for k in 1..poly.len() - 1 {
                    let c = [poly[0], poly[k], poly[k + 1]];
                    let proj = c.map(|x| vertex::project(x.clip, w, h));
                    let tri = Drawn {
                        c,
                        proj,
                        fixed: None,
                        found: Found::Nothing,
                        face,
                        flat,
                    };
                    self.draw(ctx, &tri, counters);
                }
            }
            self.poly = poly;
        } else {
            stats.drawn += 1;
            let fixed = tri.map(|i| self.snapped[i as usize].fixed());
            let tri = Drawn {
                c: corners,
                proj: tri.map(|i| self.proj[i as usize]),
                fixed: Some(fixed),
                found,
                face,
                flat,
            };
            self.draw(ctx, &tri, counters);
        }
    }
}
