//! A small terminal model for the tests: it applies the bytes cellrast
//! writes (printable UTF-8, CUP/CUF/CUU/CUD/CUB, ED, SGR, private modes)
//! to a grid of cells, so a test can read back what a terminal would show.

#![allow(dead_code)]

use cellrast::cells::palette::{ANSI16, palette_256};
use cellrast::cells::{Cell, Grid, Rgb};

/// The emulated terminal.
pub struct Vt {
    pub main: Grid,
    pub alt: Grid,
    pub in_alt: bool,
    pub cursor_visible: bool,
    pub sync: bool,
    x: u32,
    y: u32,
    pending_wrap: bool,
    fg: Option<Rgb>,
    bg: Option<Rgb>,
    /// Snapshots of the alternate screen at every end of synchronized update.
    pub frames: Vec<Grid>,
    /// Frame snapshots' byte offsets in the stream.
    pub offsets: Vec<usize>,
    consumed: usize,
}

impl Vt {
    pub fn new(w: u32, h: u32) -> Self {
        Vt {
            main: Grid::new(w, h),
            alt: Grid::new(w, h),
            in_alt: false,
            cursor_visible: true,
            sync: false,
            x: 0,
            y: 0,
            pending_wrap: false,
            fg: None,
            bg: None,
            frames: Vec::new(),
            offsets: Vec::new(),
            consumed: 0,
        }
    }

    /// The screen being drawn on.
    pub fn screen(&mut self) -> &mut Grid {
        if self.in_alt {
            &mut self.alt
        } else {
            &mut self.main
        }
    }

    fn put(&mut self, ch: char) {
        let (w, h) = (self.main.width(), self.main.height());
        if self.pending_wrap {
            self.x = 0;
            self.y = (self.y + 1).min(h - 1);
            self.pending_wrap = false;
        }
        let cell = Cell {
            ch,
            fg: self.fg,
            bg: self.bg,
        };
        let (x, y) = (self.x as i32, self.y as i32);
        self.screen().set(x, y, cell);
        if self.x + 1 >= w {
            self.pending_wrap = true;
        } else {
            self.x += 1;
        }
    }

    fn sgr(&mut self, params: &[u32]) {
        let mut i = 0;
        if params.is_empty() {
            self.fg = None;
            self.bg = None;
        }
        while i < params.len() {
            match params[i] {
                0 => {
                    self.fg = None;
                    self.bg = None;
                }
                p @ (38 | 48) => {
                    let c = match params.get(i + 1) {
                        Some(2) => {
                            let c = [params[i + 2] as u8, params[i + 3] as u8, params[i + 4] as u8];
                            i += 4;
                            c
                        }
                        Some(5) => {
                            let c = palette_256(params[i + 2] as u8);
                            i += 2;
                            c
                        }
                        other => panic!("bad extended colour {other:?}"),
                    };
                    if p == 38 {
                        self.fg = Some(c)
                    } else {
                        self.bg = Some(c)
                    }
                }
                39 => self.fg = None,
                49 => self.bg = None,
                p @ 30..=37 => self.fg = Some(ANSI16[(p - 30) as usize]),
                p @ 90..=97 => self.fg = Some(ANSI16[(p - 90 + 8) as usize]),
                p @ 40..=47 => self.bg = Some(ANSI16[(p - 40) as usize]),
                p @ 100..=107 => self.bg = Some(ANSI16[(p - 100 + 8) as usize]),
                p => panic!("unsupported SGR {p}"),
            }
            i += 1;
        }
    }

    /// Apply a byte stream.
    pub fn feed(&mut self, bytes: &[u8]) {
        let s = String::from_utf8_lossy(bytes).into_owned();
        let mut it = s.char_indices().peekable();
        while let Some((at, c)) = it.next() {
            match c {
                '\x1b' => {
                    if it.peek().map(|p| p.1) != Some('[') {
                        continue;
                    }
                    it.next();
                    let private = it.peek().map(|p| p.1) == Some('?');
                    if private {
                        it.next();
                    }
                    let mut raw = String::new();
                    let mut fin = ' ';
                    for (_, d) in it.by_ref() {
                        if d.is_ascii_digit() || d == ';' {
                            raw.push(d);
                        } else {
                            fin = d;
                            break;
                        }
                    }
                    let params: Vec<u32> = if raw.is_empty() {
                        vec![]
                    } else {
                        raw.split(';').map(|p| p.parse().unwrap_or(0)).collect()
                    };
                    let n = |k: usize, d: u32| params.get(k).copied().filter(|&v| v > 0).unwrap_or(d);
                    let (w, h) = (self.main.width(), self.main.height());
                    match (private, fin) {
                        (true, 'h' | 'l') => {
                            let on = fin == 'h';
                            match params.first() {
                                Some(1049) => {
                                    self.in_alt = on;
                                    if on {
                                        self.alt = Grid::new(w, h);
                                    }
                                }
                                Some(25) => self.cursor_visible = on,
                                Some(2026) => {
                                    if self.sync && !on {
                                        self.frames.push(self.alt.clone());
                                        self.offsets.push(self.consumed + at);
                                    }
                                    self.sync = on;
                                }
                                _ => {}
                            }
                        }
                        (false, 'H') => {
                            self.y = (n(0, 1) - 1).min(h - 1);
                            self.x = (n(1, 1) - 1).min(w - 1);
                            self.pending_wrap = false;
                        }
                        (false, 'C') => {
                            self.x = (self.x + n(0, 1)).min(w - 1);
                            self.pending_wrap = false;
                        }
                        (false, 'D') => self.x = self.x.saturating_sub(n(0, 1)),
                        (false, 'A') => self.y = self.y.saturating_sub(n(0, 1)),
                        (false, 'B') => self.y = (self.y + n(0, 1)).min(h - 1),
                        (false, 'J') => {
                            let blank = Cell {
                                ch: ' ',
                                fg: None,
                                bg: self.bg,
                            };
                            let g = self.screen();
                            for c in g.cells.iter_mut() {
                                *c = blank;
                            }
                        }
                        (false, 'm') => self.sgr(&params),
                        _ => {}
                    }
                }
                '\r' => {
                    self.x = 0;
                    self.pending_wrap = false;
                }
                '\n' => self.y = (self.y + 1).min(self.main.height() - 1),
                c if !c.is_control() => self.put(c),
                _ => {}
            }
        }
        self.consumed += s.len();
    }
}
