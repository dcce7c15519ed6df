//! Keyboard input without crossterm's event reader: bytes from stdin,
//! parsed into [`Key`]s.
//!
//! crossterm 0.29's reader spins forever once stdin reaches end of file
//! (a closed terminal: `read` returns 0 and it reads again), so a session
//! whose terminal went away would never notice. Here [`Reader::wait`] polls
//! stdin with a timeout and reports end of file as [`Input::Closed`], and
//! [`KeyParser`] — pure, tested without a terminal — turns bytes into keys:
//! printable characters, Ctrl-C, Esc, and the arrow keys in both cursor
//! modes (`ESC [ A` and `ESC O A`). Other escape sequences are skipped. A
//! lone `ESC` at the end of a read is held until the next wait times out,
//! so an arrow split across two reads is still an arrow.

use std::io::Read;
use std::os::fd::AsFd;
use std::time::Duration;

use super::state::Key;

/// What a wait brought.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Input {
    /// Keys, possibly none (timeout).
    Keys(Vec<Key>),
    /// Stdin reached end of file or hung up: the terminal is gone.
    Closed,
}

/// Bytes → keys, across reads.
#[derive(Clone, Debug, Default)]
pub struct KeyParser {
    pending: Vec<u8>,
}

impl KeyParser {
    /// Parse `bytes` (after anything pending) into `out`.
    pub fn feed(&mut self, bytes: &[u8], out: &mut Vec<Key>) {
        self.pending.extend_from_slice(bytes);
        let buf = std::mem::take(&mut self.pending);
        let mut i = 0;
        while i < buf.len() {
            let b = buf[i];
            match b {
                0x03 => {
                    out.push(Key::CtrlC);
                    i += 1;
                }
                0x1b => {
                    match buf.get(i + 1) {
                        None => {
                            // Maybe the start of a sequence: wait for more.
                            self.pending = buf[i..].to_vec();
                            return;
                        }
                        Some(b'[') | Some(b'O') => {
                            // CSI or SS3: parameters, then a final byte.
                            let mut j = i + 2;
                            while j < buf.len() && !(0x40..=0x7e).contains(&buf[j]) {
                                j += 1;
                            }
                            if j >= buf.len() {
                                self.pending = buf[i..].to_vec();
                                return;
                            }
                            match buf[j] {
                                b'A' => out.push(Key::Up),
                                b'B' => out.push(Key::Down),
                                b'C' => out.push(Key::Right),
                                b'D' => out.push(Key::Left),
                                _ => {}
                            }
                            i = j + 1;
                        }
                        Some(_) => {
                            out.push(Key::Esc);
                            i += 1;
                        }
                    }
                }
                _ => {
                    // One UTF-8 character (or a stray byte, skipped).
                    let len = match b {
                        0x00..=0x7f => 1,
                        0xc0..=0xdf => 2,
                        0xe0..=0xef => 3,
                        0xf0..=0xf7 => 4,
                        _ => 1,
                    };
                    if i + len > buf.len() {
                        self.pending = buf[i..].to_vec();
                        return;
                    }
                    if let Ok(s) = std::str::from_utf8(&buf[i..i + len])
                        && let Some(c) = s.chars().next()
                        && !c.is_control()
                    {
                        out.push(Key::Char(c));
                    }
                    i += len;
                }
            }
        }
    }

    /// A wait timed out: a held lone `ESC` was the Esc key.
    pub fn timeout(&mut self, out: &mut Vec<Key>) {
        if self.pending == [0x1b] {
            out.push(Key::Esc);
        }
        self.pending.clear();
    }
}

/// Reads stdin with a timeout.
#[derive(Debug, Default)]
pub struct Reader {
    parser: KeyParser,
}

impl Reader {
    /// Wait up to `timeout` for input.
    pub fn wait(&mut self, timeout: Duration) -> std::io::Result<Input> {
        let stdin = std::io::stdin();
        let fd = stdin.as_fd();
        let mut fds = [rustix::event::PollFd::new(&fd, rustix::event::PollFlags::IN)];
        let ts = rustix::event::Timespec {
            tv_sec: timeout.as_secs() as _,
            tv_nsec: timeout.subsec_nanos() as _,
        };
        let mut keys = Vec::new();
        let ready = match rustix::event::poll(&mut fds, Some(&ts)) {
            Ok(n) => n,
            Err(rustix::io::Errno::INTR) => 0,
            Err(e) => return Err(e.into()),
        };
        if ready == 0 {
            self.parser.timeout(&mut keys);
            return Ok(Input::Keys(keys));
        }
        let flags = fds[0].revents();
        let mut buf = [0u8; 1024];
        let n = if flags.contains(rustix::event::PollFlags::IN) {
            match stdin.lock().read(&mut buf) {
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => return Ok(Input::Keys(keys)),
                Err(_) => 0,
            }
        } else {
            0 // hang-up or error without data
        };
        if n == 0 {
            return Ok(Input::Closed);
        }
        self.parser.feed(&buf[..n], &mut keys);
        Ok(Input::Keys(keys))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(chunks: &[&[u8]]) -> Vec<Key> {
        let mut p = KeyParser::default();
        let mut out = Vec::new();
        for c in chunks {
            p.feed(c, &mut out);
        }
        p.timeout(&mut out);
        out
    }

    #[test]
    fn characters_arrows_and_controls() {
        assert_eq!(keys(&[b"qc "]), [Key::Char('q'), Key::Char('c'), Key::Char(' ')]);
        assert_eq!(
            keys(&[b"\x1b[A\x1b[B\x1b[C\x1b[D"]),
            [Key::Up, Key::Down, Key::Right, Key::Left]
        );
        assert_eq!(keys(&[b"\x1bOA\x1bOD"]), [Key::Up, Key::Left]);
        assert_eq!(keys(&[b"\x03"]), [Key::CtrlC]);
        assert_eq!(keys(&[b"\x1b"]), [Key::Esc]);
        assert_eq!(keys(&[b"\x1bq"]), [Key::Esc, Key::Char('q')]);
        assert_eq!(keys(&["é".as_bytes()]), [Key::Char('é')]);
    }

    #[test]
    fn sequences_split_across_reads_and_unknown_ones() {
        assert_eq!(keys(&[b"\x1b", b"[", b"C"]), [Key::Right]);
        assert_eq!(keys(&[b"\x1b[1;5", b"Cs"]), [Key::Right, Key::Char('s')]);
        assert_eq!(keys(&[b"\x1b[200~x"]), [Key::Char('x')]);
        assert_eq!(keys(&[&[0xc3], &[0xa9]]), [Key::Char('é')]);
        assert_eq!(keys(&[b"\r\n\t"]), []);
    }
}
