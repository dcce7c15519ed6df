//! Wavefront OBJ loading: text → [`Mesh`].
//!
//! Input: OBJ text (`v`, `vn` and `f` are read; `vt` lines and the faces'
//! `vt` indices are checked as `vn` are but not used, since nothing is
//! textured; groups, materials, lines, points and unknown keywords are
//! skipped). An empty index field (`1/`, `1//`, `1//3`) is an absent one,
//! and an index may have a `+` sign, as in tinyobjloader and Blender. Output: an indexed
//! [`Mesh`] whose vertices are the distinct (position, normal) pairs of the
//! face corners, each polygon fanned into triangles from its first corner.
//! Every refusal is an [`Error::Input`] naming the 1-based line.
//!
//! Cost: one pass over the text with no per-line allocation, one hash
//! lookup per face corner; memory O(vertices + triangles), bounded by
//! [`MAX_TRIANGLES`]. A million triangles parse in a fraction of a second.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::num::IntErrorKind;
use std::path::Path;

use glam::Vec3;

use crate::error::Error;
use crate::mesh::{MAX_TRIANGLES, Mesh};

/// The largest OBJ file read: 1 GiB, several times what a mesh of
/// [`MAX_TRIANGLES`] takes as text.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The normal index of a corner without `vn`.
const NO_NORMAL: u32 = u32::MAX;

fn input(path: &Path, line: Option<usize>, why: impl Into<String>) -> Error {
    Error::Input {
        path: path.to_path_buf(),
        line,
        why: why.into(),
    }
}

/// Read and parse a file (non-UTF-8 content is an error naming the first bad line).
pub fn load(path: &Path) -> Result<Mesh, Error> {
    load_limited(path, MAX_TRIANGLES, "")
}

/// [`load`] with at most `max_triangles`; `note` follows the count in the
/// refusal (what the limit is).
pub(crate) fn load_limited(path: &Path, max_triangles: usize, note: &str) -> Result<Mesh, Error> {
    let bytes = crate::error::read_input(path, "OBJ file", MAX_FILE_BYTES)?;
    match std::str::from_utf8(&bytes) {
        // A UTF-8 byte-order mark is not part of the first line.
        Ok(text) => parse_limited(
            text.strip_prefix('\u{feff}').unwrap_or(text),
            path,
            max_triangles,
            note,
        ),
        Err(e) => {
            let line = crate::error::line_at(&bytes, e.valid_up_to());
            Err(input(path, Some(line), "file is not UTF-8 text"))
        }
    }
}

/// Parse OBJ text; `path` is only used in error messages.
pub fn parse(text: &str, path: &Path) -> Result<Mesh, Error> {
    parse_limited(text, path, MAX_TRIANGLES, "")
}

fn parse_limited(text: &str, path: &Path, max_triangles: usize, note: &str) -> Result<Mesh, Error> {
    let mut b = Builder {
        max_triangles,
        note,
        ..Builder::default()
    };
    for (i, line) in text.lines().enumerate() {
        b.line(line).map_err(|why| input(path, Some(i + 1), why))?;
    }
    if b.triangles.is_empty() {
        return Err(input(path, None, "file has no faces"));
    }
    Ok(b.finish())
}

/// Parser state: the OBJ lists defined so far and the mesh being built.
#[derive(Default)]
struct Builder<'n> {
    max_triangles: usize,
    /// Follows the count where the cap is passed.
    note: &'n str,
    /// OBJ `v` positions, in file order.
    v: Vec<Vec3>,
    /// OBJ `vn` normals, normalised (zero if zero-length).
    vn: Vec<Vec3>,
    /// How many `vt` lines so far (only checked: nothing is textured).
    vt: usize,
    /// Output vertex positions.
    positions: Vec<Vec3>,
    /// The `vn` index of each output vertex, or [`NO_NORMAL`].
    normal_of: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    /// (position index, normal index) → output vertex.
    seen: HashMap<(u32, u32), u32>,
    /// The current face's output vertices (reused between faces).
    corners: Vec<u32>,
}

impl Builder<'_> {
    fn line(&mut self, line: &str) -> Result<(), String> {
        let data = line.split_once('#').map_or(line, |(data, _)| data);
        let mut tokens = data.split_ascii_whitespace();
        match tokens.next() {
            Some("v") => {
                let p = vec3(&mut tokens)?;
                self.v.push(p);
            }
            Some("vt") => {
                texture(&mut tokens)?;
                self.vt += 1;
            }
            Some("vn") => {
                let n = vec3(&mut tokens)?;
                self.vn.push(n.try_normalize().unwrap_or(Vec3::ZERO));
            }
            Some("f") => self.face(tokens)?,
            _ => {}
        }
        Ok(())
    }

    fn face<'a>(&mut self, tokens: impl Iterator<Item = &'a str>) -> Result<(), String> {
        let max = self.max_triangles;
        let note = self.note;
        let too_many = || format!("more than {max} triangles{note}");
        self.corners.clear();
        for corner in tokens {
            // Checked per corner, so a giant polygon fails before it allocates.
            if self.triangles.len() + self.corners.len() > max + 2 {
                return Err(too_many());
            }
            let vertex = self.corner(corner)?;
            self.corners.push(vertex);
        }
        let n = self.corners.len();
        if n < 3 {
            return Err(format!("face needs at least 3 vertices, got {n}"));
        }
        if self.triangles.len() + (n - 2) > max {
            return Err(too_many());
        }
        if let Some((&first, rest)) = self.corners.split_first() {
            for (&b, &c) in rest.iter().zip(rest.iter().skip(1)) {
                self.triangles.push([first, b, c]);
            }
        }
        Ok(())
    }

    /// Resolve one `v`, `v/vt`, `v//vn` or `v/vt/vn` corner to an output vertex.
    fn corner(&mut self, corner: &str) -> Result<u32, String> {
        let mut parts = corner.split('/');
        let v = parts.next().unwrap_or_default();
        let vt = parts.next();
        let vn = parts.next();
        if parts.next().is_some() {
            return Err(format!(
                "expected a face corner v, v/vt, v//vn or v/vt/vn, got {corner:?}"
            ));
        }
        let p = resolve(v, self.v.len(), "face index", "vertices")?;
        if let Some(s) = vt.filter(|s| !s.is_empty()) {
            resolve(s, self.vt, "texture coordinate index", "texture coordinates")?;
        }
        let n = match vn {
            Some(s) if !s.is_empty() => resolve(s, self.vn.len(), "normal index", "normals")?,
            _ => NO_NORMAL,
        };
        match self.seen.entry((p, n)) {
            Entry::Occupied(e) => Ok(*e.get()),
            Entry::Vacant(e) => {
                let index =
                    u32::try_from(self.positions.len()).map_err(|_| "too many vertices".to_string())?;
                let position = self.v.get(p as usize).copied().unwrap_or(Vec3::ZERO);
                self.positions.push(position);
                self.normal_of.push(n);
                e.insert(index);
                Ok(index)
            }
        }
    }

    fn finish(self) -> Mesh {
        let smooth = self.normal_of.iter().any(|&n| n != NO_NORMAL);
        let vn = |n: u32| self.vn.get(n as usize).copied().unwrap_or(Vec3::ZERO);
        let mut normals: Vec<Vec3> = if smooth {
            self.normal_of.iter().map(|&n| vn(n)).collect()
        } else {
            vec![Vec3::ZERO; self.positions.len()]
        };
        if smooth && self.normal_of.contains(&NO_NORMAL) {
            // Corners without `vn`: average the unit normals of their faces.
            let at = |i: u32| self.positions.get(i as usize).copied().unwrap_or(Vec3::ZERO);
            let mut sum = vec![Vec3::ZERO; self.positions.len()];
            for t in &self.triangles {
                let [a, b, c] = t.map(at);
                let face = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::ZERO);
                for &i in t {
                    if let Some(s) = sum.get_mut(i as usize) {
                        *s += face;
                    }
                }
            }
            for ((normal, &n), s) in normals.iter_mut().zip(&self.normal_of).zip(sum) {
                if n == NO_NORMAL {
                    *normal = s.try_normalize().unwrap_or(Vec3::ZERO);
                }
            }
        }
        Mesh {
            smooth,
            ..Mesh::new(self.positions, normals, self.triangles)
        }
    }
}

/// The largest coordinate an OBJ may hold. A product of two coordinates
/// (a cross product, a squared length) must stay finite in `f32`, which
/// ends at 3.4·10³⁸: `v 3e38 …` was accepted and its faces all culled,
/// their normals NaN. Under 10¹⁶ those products are under 10³², with room
/// for a scene's `scale`; a model that large wants rescaling anyway.
pub const MAX_COORDINATE: f32 = 1e16;

/// Three finite coordinates within [`MAX_COORDINATE`]; anything after
/// them (`w`, colours) is ignored.
fn vec3<'a>(tokens: &mut impl Iterator<Item = &'a str>) -> Result<Vec3, String> {
    let mut xyz = [0.0f32; 3];
    for (c, axis) in xyz.iter_mut().zip(["x", "y", "z"]) {
        let token = tokens.next();
        *c = number(token, axis, "coordinate")?;
        if c.abs() > MAX_COORDINATE {
            return Err(format!(
                "{axis} coordinate {} is beyond ±1e16, where products of coordinates overflow f32; rescale the model",
                token.unwrap_or_default()
            ));
        }
    }
    Ok(Vec3::from_array(xyz))
}

/// A `vt` line's numbers: `u`, and optionally `v` and `w`, finite; more
/// than three is an error, as are none.
fn texture<'a>(tokens: &mut impl Iterator<Item = &'a str>) -> Result<(), String> {
    number(tokens.next(), "u", "texture coordinate")?;
    for axis in ["v", "w"] {
        match tokens.next() {
            Some(token) => number(Some(token), axis, "texture coordinate")?,
            None => return Ok(()),
        };
    }
    match tokens.next() {
        Some(token) => Err(format!(
            "expected at most 3 texture coordinates (u v w), got more: {token:?}"
        )),
        None => Ok(()),
    }
}

/// A finite number, the `axis` `what` of its line (`x` `coordinate`):
/// a missing, malformed or non-finite token is refused in those words.
fn number(token: Option<&str>, axis: &str, what: &str) -> Result<f32, String> {
    let token = token.ok_or_else(|| format!("expected a number for the {axis} {what}, got nothing"))?;
    let c: f32 = token
        .parse()
        .map_err(|_| format!("expected a number for the {axis} {what}, got {token:?}"))?;
    match c.is_finite() {
        true => Ok(c),
        false => Err(format!("{axis} {what} is not finite: {token:?}")),
    }
}

/// A 1-based or negative (relative) OBJ index into a list of `count` elements.
fn resolve(s: &str, count: usize, what: &str, things: &str) -> Result<u32, String> {
    let out_of_range = || format!("{what} {s} is out of range ({count} {things} so far)");
    let k: i64 = match s.parse() {
        Ok(k) => k,
        Err(e) if matches!(e.kind(), IntErrorKind::PosOverflow | IntErrorKind::NegOverflow) => {
            return Err(out_of_range());
        }
        Err(_) => return Err(format!("expected an integer {what}, got {s:?}")),
    };
    let index = match k {
        0 => return Err(format!("{what} 0: OBJ indices start at 1")),
        1.. => k - 1,
        _ => i64::try_from(count).unwrap_or(i64::MAX) + k,
    };
    let index = usize::try_from(index)
        .ok()
        .filter(|&i| i < count)
        .ok_or_else(out_of_range)?;
    u32::try_from(index)
        .ok()
        .filter(|&i| i != NO_NORMAL)
        .ok_or_else(|| format!("{what} {s}: too many {things}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(text: &str) -> Mesh {
        parse(text, Path::new("t.obj")).unwrap()
    }

    /// The error's line and message.
    fn fails(text: &str) -> (Option<usize>, String) {
        match parse_limited(text, Path::new("t.obj"), 4, "") {
            Err(Error::Input { line, why, .. }) => (line, why),
            other => panic!("expected an input error, got {other:?}"),
        }
    }

    fn assert_fails(text: &str, line: usize, part: &str) {
        let (l, why) = fails(text);
        assert_eq!(l, Some(line), "{why}");
        assert!(why.contains(part), "{why:?} lacks {part:?}");
    }

    const SQUARE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

    #[test]
    fn quads_with_normals_dedup_by_position_and_normal() {
        // Two faces of a cube sharing the edge 2-3, each with its own normal.
        let text = "# cube-ish\no cube\nmtllib x.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                    v 1 0 -1\nv 1 1 -1\nvn 0 0 2\nvn 1 0 0\nvt 0 0\ns 1\nusemtl red\ng side\n\
                    f 1//1 2//1 3//1 4//1\nf 2//2 5//2 6//2 3//2   # right\nl 1 2\np 1\n";
        let m = ok(text);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]);
        assert_eq!(m.positions.len(), 8);
        assert_eq!(m.positions[4], m.positions[1]);
        assert_eq!(m.normals()[0], Vec3::Z);
        assert_eq!(m.normals()[4], Vec3::X);
        assert!(m.smooth && !m.convex);
        // The same corners without normals share vertices.
        let vt = "vt 0 0\n".repeat(7);
        let m = ok(&format!(
            "{SQUARE}v 1 0 -1\nv 1 1 -1\n{vt}f 1 2 3 4\nf 2/1 5 6 3/7\n"
        ));
        assert_eq!(m.positions.len(), 6);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]]);
        assert!(!m.smooth);
        assert_eq!(m.normals(), vec![Vec3::ZERO; 6]);
    }

    #[test]
    fn negative_indices_are_relative() {
        let m = ok(&format!(
            "{SQUARE}vn 0 0 1\nf -4//-1 -3//1 -2//-1\nv 5 5 0\nf -1 -2 -3\n"
        ));
        assert_eq!(m.triangles, vec![[0, 1, 2], [3, 4, 5]]);
        assert_eq!(m.positions[3], Vec3::new(5.0, 5.0, 0.0));
        assert_eq!(m.positions[5], Vec3::new(1.0, 1.0, 0.0));
        // Corners without vn in a smooth mesh get the averaged face normal.
        assert_eq!(m.normals()[4], Vec3::Z);
    }

    #[test]
    fn thousand_gon_is_a_fan() {
        let mut text = String::new();
        for i in 0..1000 {
            let a = i as f32 / 1000.0 * std::f32::consts::TAU;
            text += &format!("v {} {} 0\n", a.cos(), a.sin());
        }
        text += "f";
        for i in 1..=1000 {
            text += &format!(" {i}");
        }
        let m = ok(&text);
        assert_eq!(m.len(), 998);
        assert_eq!(m.triangles[997], [0, 998, 999]);
    }

    #[test]
    fn crlf_tabs_and_comments() {
        let m = ok("v 0 0 0\r\nv\t1  0 0 # x\r\n\r\n  v 0 1 0\r\nf 1 2 3\r\n");
        assert_eq!(m.len(), 1);
        assert_eq!(m.positions[2], Vec3::Y);
    }

    #[test]
    fn zero_length_normal_is_zero() {
        let m = ok(&format!("{SQUARE}vn 0 0 0\nf 1//1 2//1 3//1\n"));
        assert_eq!(m.normals(), vec![Vec3::ZERO; 3]);
        assert!(m.smooth);
    }

    #[test]
    fn errors_name_the_line() {
        assert_fails(
            &format!("{SQUARE}f 0 1 2\n"),
            5,
            "face index 0: OBJ indices start at 1",
        );
        assert_fails(
            &format!("{SQUARE}\nf 1 2 12\n"),
            6,
            "face index 12 is out of range (4 vertices so far)",
        );
        assert_fails(&format!("{SQUARE}f 1 2 -5\n"), 5, "out of range");
        assert_fails(
            &format!("{SQUARE}f 1 2 99999999999999999999\n"),
            5,
            "out of range",
        );
        assert_fails(
            &format!("{SQUARE}f 1 2 -99999999999999999999\n"),
            5,
            "out of range",
        );
        assert_fails(
            &format!("{SQUARE}f 1 2 3//1\n"),
            5,
            "normal index 1 is out of range (0 normals",
        );
        assert_fails(
            &format!("{SQUARE}f 1 2\n"),
            5,
            "face needs at least 3 vertices, got 2",
        );
        assert_fails(
            &format!("{SQUARE}f 1 x 3\n"),
            5,
            "expected an integer face index, got \"x\"",
        );
        assert_fails(&format!("{SQUARE}f 1 2/3/4/5 3\n"), 5, "expected a face corner");
        assert_fails(
            "v 1 abc 3\n",
            1,
            "expected a number for the y coordinate, got \"abc\"",
        );
        assert_fails("v 1 2\n", 1, "for the z coordinate, got nothing");
        assert_fails("# a\nvn 1 2 nan\n", 2, "coordinate is not finite");
        assert_fails("v inf 0 0\n", 1, "coordinate is not finite");
        assert_fails("v 1e39 0 0\n", 1, "coordinate is not finite");
        assert_fails("v 0 0 0\nv 3e38 3e38 0\n", 2, "beyond ±1e16");
        assert_fails("vn 0 -2e16 0\n", 1, "y coordinate -2e16 is beyond");
        // The limit in these tests is 4 triangles.
        assert_fails(
            &format!("{SQUARE}f 1 2 3 4\nf 1 2 3 4\nf 1 2 3\n"),
            7,
            "more than 4 triangles",
        );
        assert_fails(
            &format!("{SQUARE}f 1 2 3 4 1 2 3 4 1 2 3\n"),
            5,
            "more than 4 triangles",
        );
    }

    /// `vt` references are checked as `vn` ones are (texture coordinates
    /// are otherwise unused); empty fields are absent ones, and a `+`
    /// sign is allowed on any index.
    #[test]
    fn texture_coordinates_are_checked_like_normals() {
        for (face, part) in [
            (
                "f 1/x 2/x 3/x",
                "expected an integer texture coordinate index, got \"x\"",
            ),
            (
                "f 1/0 2/0 3/0",
                "texture coordinate index 0: OBJ indices start at 1",
            ),
            (
                "f 1/5 2/5 3/5",
                "texture coordinate index 5 is out of range (0 texture coordinates so far)",
            ),
            ("f 1/-1 2 3", "texture coordinate index -1 is out of range"),
        ] {
            assert_fails(&format!("{SQUARE}{face}\n"), 5, part);
        }
        assert_fails(
            "vt a b\n",
            1,
            "expected a number for the u texture coordinate, got \"a\"",
        );
        assert_fails("vt 0 b\n", 1, "for the v texture coordinate, got \"b\"");
        assert_fails("vt\n", 1, "got nothing");
        assert_fails("vt 0 0 0 0\n", 1, "at most 3 texture coordinates");
        assert_fails("vt nan\n", 1, "not finite");
        let m = ok(&format!(
            "{SQUARE}vt 0 0\nvt 1\nvt 1 1 0\nf 1/1 2/2 3/3\nf 1/ 3/ 4/\nf +1/+1 +3/-1 +4//\n"
        ));
        assert_eq!(m.len(), 3);
        assert_eq!(m.positions.len(), 4);
        assert_fails(
            &format!("{SQUARE}vt 0 0\nf 1/1 2/2 3/1\n"),
            6,
            "texture coordinate index 2 is out of range (1 texture coordinates so far)",
        );
    }

    #[test]
    fn no_faces_is_an_error() {
        assert_eq!(fails("").0, None);
        assert!(fails("").1.contains("no faces"));
        assert!(fails(SQUARE).1.contains("no faces"));
    }

    #[test]
    fn load_rejects_binary_and_missing_files() {
        let path = std::env::temp_dir().join(format!("cellrast-obj-test-{}.obj", std::process::id()));
        std::fs::write(&path, b"v 0 0 0\nv 1 0 0\n\xff\xfe\x00garbage\nf 1 2 3\n").unwrap();
        let result = load(&path);
        std::fs::remove_file(&path).unwrap();
        match result {
            Err(Error::Input { line, why, .. }) => {
                assert_eq!(line, Some(3));
                assert!(why.contains("UTF-8"), "{why}");
            }
            other => panic!("expected an input error, got {other:?}"),
        }
        assert!(matches!(load(&path), Err(Error::Input { line: None, .. })));
    }

    /// Devices and directories are refused before any read (`/dev/zero`
    /// would otherwise fill memory); a byte-order mark is not a keyword.
    #[test]
    fn load_refuses_devices_and_skips_a_byte_order_mark() {
        for dev in ["/dev/zero", "/dev/null"] {
            if std::path::Path::new(dev).exists() {
                match load(std::path::Path::new(dev)) {
                    Err(Error::Input { why, .. }) => assert!(why.contains("not a file"), "{dev}: {why}"),
                    other => panic!("{dev}: expected an input error, got {other:?}"),
                }
            }
        }
        let dir = std::env::temp_dir();
        assert!(matches!(load(&dir), Err(Error::Input { why, .. }) if why.contains("directory")));
        let path = dir.join(format!("cellrast-obj-bom-{}.obj", std::process::id()));
        std::fs::write(&path, "\u{feff}v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        let mesh = load(&path);
        std::fs::remove_file(&path).unwrap();
        assert_eq!(mesh.unwrap().triangles().len(), 1);
    }
}
