//! Colour depth: truecolor, the xterm 256 palette, the 16 ANSI colours, or
//! none, and quantization to them. (Which depth `--color auto` means is
//! decided in `config::color_mode`; the SGR bytes are written by
//! `encode::ansi`.)
//!
//! Input: 8-bit colours from the [`Grid`](super::Grid). Output: SGR
//! parameter strings (`38;2;r;g;b`, `38;5;n`, `31`…). Quantization picks
//! the nearest palette entry by a luma-weighted RGB distance (green counts
//! most, as the eye sees it), so a grey ramp stays grey. Cost: 256-colour
//! quantization is O(1) per colour (cube and grey ramp are solved
//! directly); 16-colour is a scan of 16 entries.

use super::Rgb;

/// The colour depth frames are encoded in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ColorMode {
    /// 24-bit SGR colours.
    Truecolor,
    /// xterm's 6×6×6 cube plus 24 greys.
    #[serde(rename = "256")]
    C256,
    /// The 16 ANSI colours.
    #[serde(rename = "16")]
    C16,
    /// Glyphs only.
    #[default]
    None,
}

impl ColorMode {
    /// The CLI name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ColorMode::Truecolor => "truecolor",
            ColorMode::C256 => "256",
            ColorMode::C16 => "16",
            ColorMode::None => "none",
        }
    }
}

/// How far 256-colour palette entry `p` looks from the wanted colour `c`: squared
/// channel differences weighted 2 + r/256, 4 and 2 + (255 − r)/256 (×256),
/// `r` being `c`'s red — the "redmean" weighting, with the mean taken as the
/// wanted colour's own so that the weights do not depend on the candidate
/// and the nearest entry of a grid of levels is each channel's nearest
/// level. (Rec. 709 luma weights, used before, gave blue a tenth of green's
/// weight, and dark blues went grey: (33, 66, 132) became grey 237.)
fn distance(c: Rgb, p: Rgb) -> u32 {
    weighted(c, p, weights(c))
}

/// Squared channel differences of `a` and `b`, weighted by `w`.
fn weighted(a: Rgb, b: Rgb, w: [u32; 3]) -> u32 {
    (0..3)
        .map(|i| {
            let x = i32::from(a[i]) - i32::from(b[i]);
            (x * x) as u32 * w[i]
        })
        .sum()
}

/// The distance the 16 colours are chosen by: Rec. 709 luma weights on
/// squared differences. Among 16 entries, four of them greys, [`distance`]
/// sends medium blues to grey (the cube's middle face, (33, 66, 132),
/// to 90 rather than 94); weighing brightness first keeps them blue.
fn distance_16(a: Rgb, b: Rgb) -> u32 {
    weighted(a, b, [2126, 7152, 722])
}

/// [`distance`]'s channel weights for the wanted colour `c` (×256).
fn weights(c: Rgb) -> [u32; 3] {
    let r = u32::from(c[0]);
    [512 + r, 1024, 512 + 255 - r]
}

const CUBE_LEVELS: [u8; 6] = [0, 95, 135, 175, 215, 255];

fn nearest_level(v: u8) -> usize {
    // Levels are 0, 95, then every 40: solve directly.
    if v < 48 {
        0
    } else if v < 115 {
        1
    } else {
        ((usize::from(v) - 35) / 40).min(5)
    }
}

/// The xterm palette entry nearest to `c` (16..=255).
#[must_use]
pub fn to_256(c: Rgb) -> u8 {
    let idx = c.map(nearest_level);
    let cube = [CUBE_LEVELS[idx[0]], CUBE_LEVELS[idx[1]], CUBE_LEVELS[idx[2]]];
    let cube_i = 16 + 36 * idx[0] + 6 * idx[1] + idx[2];
    // Grey ramp 8, 18, …, 238: the nearest level to the weighted mean
    // (the distance is a quadratic in the level, centred there).
    let w = weights(c);
    let sum = w[0] + w[1] + w[2];
    let mean10 = (0..3).map(|i| 10 * w[i] * u32::from(c[i])).sum::<u32>() / sum; // ×10
    let g = if mean10 < 80 {
        0
    } else {
        ((mean10 - 80 + 50) / 100).min(23)
    };
    let grey = (8 + 10 * g) as u8;
    if distance(c, [grey; 3]) < distance(c, cube) {
        232 + g as u8
    } else {
        cube_i as u8
    }
}

/// The 16 ANSI colours as xterm shows them.
pub const ANSI16: [Rgb; 16] = [
    [0, 0, 0],
    [205, 0, 0],
    [0, 205, 0],
    [205, 205, 0],
    [0, 0, 238],
    [205, 0, 205],
    [0, 205, 205],
    [229, 229, 229],
    [127, 127, 127],
    [255, 0, 0],
    [0, 255, 0],
    [255, 255, 0],
    [92, 92, 255],
    [255, 0, 255],
    [0, 255, 255],
    [255, 255, 255],
];

/// The ANSI colour (1..16) a drawn colour `c` becomes: the nearest entry,
/// except that nothing drawn becomes black (0). Sixteen colours have no
/// entry between black and the dim ones, so every dark colour — a cube's
/// face lit by ambient light alone — went to black, which on a dark
/// terminal is the background: the face vanished. A colour whose nearest
/// entry is black takes the dim entry of its hue instead: each channel
/// over half of the largest is one of the entry's primaries (ANSI
/// numbers colours as red + 2·green + 4·blue), and all three (a grey)
/// or none (black itself) give grey 8 rather than the brighter 7, and so
/// does a colour nearer grey 8 than its hue's entry.
#[must_use]
pub fn to_16(c: Rgb) -> u8 {
    let nearest = (0..16u8)
        .min_by_key(|&i| distance_16(c, ANSI16[usize::from(i)]))
        .unwrap_or(7);
    if nearest != 0 {
        return nearest;
    }
    let top = c.iter().copied().max().unwrap_or(0);
    let primaries = (0..3)
        .filter(|&k| 2 * u16::from(c[k]) > u16::from(top))
        .map(|k| 1u8 << k)
        .sum::<u8>();
    match primaries {
        0 | 0b111 => 8,
        // Grey 8 where it is nearer than the hue's entry, so that the
        // bands stay in order of brightness: dark green (0, 60, 0) is
        // grey like (0, 100, 0), and only a brighter green is green.
        hue if distance_16(c, ANSI16[8]) < distance_16(c, ANSI16[usize::from(hue)]) => 8,
        hue => hue,
    }
}

/// The RGB of xterm palette entry `i` (16..=255; below 16, the ANSI colour).
#[must_use]
pub fn palette_256(i: u8) -> Rgb {
    if i < 16 {
        ANSI16[usize::from(i)]
    } else if i >= 232 {
        [8 + 10 * (i - 232); 3]
    } else {
        let k = usize::from(i - 16);
        [CUBE_LEVELS[k / 36], CUBE_LEVELS[k / 6 % 6], CUBE_LEVELS[k % 6]]
    }
}

/// The colour `c` becomes in `mode` (itself in truecolor): quantizing a
/// quantized colour changes nothing.
#[must_use]
pub fn quantize(mode: ColorMode, c: Rgb) -> Rgb {
    match mode {
        ColorMode::Truecolor | ColorMode::None => c,
        ColorMode::C256 => palette_256(to_256(c)),
        ColorMode::C16 => ANSI16[usize::from(to_16(c))],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quantized colour quantizes to itself in every mode: the diff
    /// encoder skips a cell equal to what the screen shows without
    /// quantizing it again.
    #[test]
    fn quantizing_is_idempotent() {
        let mut next = 0x2545_f491u32;
        let mut colours: Vec<Rgb> = (0..=255u8).map(palette_256).collect();
        colours.extend(ANSI16);
        colours.extend((0..20_000).map(|_| {
            next = next.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
            let b = next.to_le_bytes();
            [b[1], b[2], b[3]]
        }));
        for mode in [
            ColorMode::Truecolor,
            ColorMode::C256,
            ColorMode::C16,
            ColorMode::None,
        ] {
            for &c in &colours {
                let q = quantize(mode, c);
                assert_eq!(quantize(mode, q), q, "{mode:?} {c:?}");
            }
        }
    }

    #[test]
    fn palette_quantization_is_nearest() {
        assert_eq!(to_256([0, 0, 0]), 16);
        assert_eq!(to_256([255, 255, 255]), 231);
        assert_eq!(to_256([255, 0, 0]), 196);
        assert_eq!(to_256([128, 128, 128]), 244);
        // Brute force over a sample of colours: nothing in the palette is nearer.
        for r in (0..=255).step_by(17) {
            for g in (0..=255).step_by(51) {
                for b in (0..=255).step_by(85) {
                    let c = [r as u8, g as u8, b as u8];
                    let best = distance(c, palette_256(to_256(c)));
                    for i in 16..=255u8 {
                        assert!(
                            distance(c, palette_256(i)) >= best,
                            "{c:?}: {i} is nearer than {}",
                            to_256(c)
                        );
                    }
                }
            }
        }
        assert_eq!(to_16([250, 10, 10]), 9);
        // Nothing drawn is black: a dark colour keeps its hue in a dim entry.
        assert_eq!(to_16([10, 10, 10]), 8);
        assert_eq!(to_16([0, 0, 0]), 8);
        assert_eq!(to_16([40, 0, 0]), 1);
        assert_eq!(to_16([0, 0, 40]), 4);
        assert_eq!(to_16([0, 30, 30]), 8);
        assert_eq!(to_16([10, 19, 38]), 4);
        assert_eq!(to_16([30, 25, 28]), 8);
        // A ramp of green leaves grey 8 for green once and does not go
        // back (dark greens went to green 205, medium ones to grey, then
        // green again). Sixteen entries cannot keep every hue in order of
        // brightness: an orange ramp is red, grey, then yellow either way.
        let entries: Vec<u8> = (1..=255u8).map(|v| to_16([0, v, 0])).collect();
        let left = entries.iter().position(|&e| e != 8).unwrap_or(entries.len());
        assert!(entries[..left].iter().all(|&e| e == 8), "{entries:?}");
        assert!(!entries[left..].contains(&8), "{entries:?}");
        // Every colour of a finer sample: the grey chosen is the nearest grey.
        for r in (0..=255).step_by(5) {
            for g in (0..=255).step_by(15) {
                for b in (0..=255).step_by(15) {
                    let c = [r as u8, g as u8, b as u8];
                    let best = distance(c, palette_256(to_256(c)));
                    assert!(
                        (232..=255u8).all(|i| distance(c, palette_256(i)) >= best),
                        "{c:?}"
                    );
                }
            }
        }
    }

    /// Dim saturated colours keep their hue: the middle face of the blue
    /// cube is blue in 256 colours, not grey. (Its darkest face, (10, 19,
    /// 38), is grey: the cube's first level above 0 is 95, and grey 28 is
    /// nearer by any measure.)
    #[test]
    fn dim_blues_stay_blue() {
        for c in [[33, 66, 132], [40, 80, 160], [30, 30, 120]] {
            let p = palette_256(to_256(c));
            assert!(p[2] > p[0] && p[2] > p[1], "{c:?} became {p:?} ({})", to_256(c));
        }
    }

    #[test]
    fn quantizing_twice_is_quantizing_once() {
        for c in [[12, 200, 99], [255, 128, 0], [90, 90, 90], [3, 3, 250]] {
            for m in [ColorMode::C256, ColorMode::C16, ColorMode::Truecolor] {
                assert_eq!(quantize(m, quantize(m, c)), quantize(m, c));
            }
        }
    }
}
