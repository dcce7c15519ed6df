//! Keyboard input without crossterm's event reader: bytes from stdin,
//! parsed into [`Key`]s.
//!
//! crossterm 0.29's reader spins forever once stdin reaches end of file
//! (a closed terminal: `read` returns 0 and it reads again), so a session
//! whose terminal went away would never notice. Here [`Reader::wait`] polls
//! stdin with a timeout and reports end of file as [`Input::Closed`], and
//! [`KeyParser`] — pure, tested without a terminal — turns bytes into keys:
//! printable characters, Ctrl-C, Ctrl-Z, Ctrl-L, Esc, and the arrow keys in both
//! cursor modes (`ESC [ A` and `ESC O A`). Other escape sequences are
//! skipped, and so is Alt+key (`ESC` then a printable byte, in one read
//! or within [`ESC_WAIT`] of the `ESC`, as terminals send it), which is
//! not the Esc key followed by the key: Alt+q does not quit. A
//! lone `ESC` at the end of a read is held until a wait times out at
//! least [`ESC_WAIT`] after it arrived, so an arrow split across two reads
//! is still an arrow — even when the next poll, as the frame loop's does,
//! has a zero timeout.

use std::os::fd::AsFd;
use std::time::{Duration, Instant};

/// How long a lone `ESC` waits for the rest of a sequence before it is
/// the Esc key (Neovim's `ttimeoutlen` default).
pub const ESC_WAIT: Duration = Duration::from_millis(50);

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
    /// When the bytes now pending started to wait.
    since: Option<Instant>,
}

impl KeyParser {
    /// Parse `bytes`, read at `now`, (after anything pending) into `out`.
    pub fn feed(&mut self, bytes: &[u8], now: Instant, out: &mut Vec<Key>) {
        self.feed_bytes(bytes, out);
        self.since = match self.pending.is_empty() {
            true => None,
            false => Some(self.since.unwrap_or(now)),
        };
    }

    fn feed_bytes(&mut self, bytes: &[u8], out: &mut Vec<Key>) {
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
                0x1a => {
                    out.push(Key::CtrlZ);
                    i += 1;
                }
                0x0c => {
                    out.push(Key::CtrlL);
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
                        Some(&next) if (0x20..0x7f).contains(&next) => {
                            // Alt+key (the key within ESC_WAIT of the
                            // ESC): no key of ours, so neither Esc nor
                            // the key.
                            i += 2;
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
                    // A lead byte not followed by continuation bytes (a
                    // Latin-1 `é`, pasted binary) is skipped alone: the
                    // keys after it are keys.
                    let rest = &buf[i + 1..buf.len().min(i + len)];
                    if rest.iter().any(|&c| !(0x80..=0xbf).contains(&c)) {
                        i += 1;
                        continue;
                    }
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

    /// A wait timed out at `now`: what is pending and has waited
    /// [`ESC_WAIT`] is final — a held lone `ESC` was the Esc key, any
    /// other unfinished sequence is dropped. Sooner, it keeps waiting.
    pub fn timeout(&mut self, now: Instant, out: &mut Vec<Key>) {
        let Some(since) = self.since else { return };
        if now.saturating_duration_since(since) < ESC_WAIT {
            return;
        }
        if self.pending == [0x1b] {
            out.push(Key::Esc);
        }
        self.pending.clear();
        self.since = None;
    }
}

/// Reads stdin with a timeout.
#[derive(Debug, Default)]
pub struct Reader {
    parser: KeyParser,
}

impl Reader {
    /// Wait up to `timeout` for input — no longer than [`ESC_WAIT`] while
    /// the parser holds an unfinished sequence, so that a lone `ESC` is
    /// the Esc key after 50 ms whatever the caller's timeout (at `--fps
    /// 0.1` it waited for the next frame, ten seconds).
    pub fn wait(&mut self, timeout: Duration) -> std::io::Result<Input> {
        let timeout = match self.parser.since {
            Some(_) => timeout.min(ESC_WAIT),
            None => timeout,
        };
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
            self.parser.timeout(Instant::now(), &mut keys);
            return Ok(Input::Keys(keys));
        }
        let flags = fds[0].revents();
        let mut buf = [0u8; 4096];
        // From the descriptor, not `Stdin`: its buffer would take in more
        // than one read hands back, and `poll` cannot see bytes held there
        // (a paste over 1 KiB left keys unread until the next key, and a
        // lone ESC so cut off from its `[A` quit the session).
        let n = if flags.contains(rustix::event::PollFlags::IN) {
            match rustix::io::read(fd, &mut buf) {
                Ok(n) => n,
                Err(rustix::io::Errno::INTR | rustix::io::Errno::AGAIN) => return Ok(Input::Keys(keys)),
                Err(_) => 0,
            }
        } else {
            0 // hang-up or error without data
        };
        if n == 0 {
            return Ok(Input::Closed);
        }
        self.parser.feed(&buf[..n], Instant::now(), &mut keys);
        Ok(Input::Keys(keys))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(chunks: &[&[u8]]) -> Vec<Key> {
        let mut p = KeyParser::default();
        let mut out = Vec::new();
        let t0 = Instant::now();
        for c in chunks {
            p.feed(c, t0, &mut out);
        }
        p.timeout(t0 + ESC_WAIT, &mut out);
        out
    }

    /// Reads and timeouts at the given milliseconds after a start.
    enum At<'a> {
        Read(u64, &'a [u8]),
        Timeout(u64),
    }

    fn timed(events: &[At]) -> Vec<Key> {
        let (mut p, mut out, t0) = (KeyParser::default(), Vec::new(), Instant::now());
        let at = |ms: u64| t0 + Duration::from_millis(ms);
        for e in events {
            match *e {
                At::Read(ms, b) => p.feed(b, at(ms), &mut out),
                At::Timeout(ms) => p.timeout(at(ms), &mut out),
            }
        }
        out
    }

    /// A byte that starts a UTF-8 character but is not followed by its
    /// continuation bytes is skipped alone: the keys after it count.
    #[test]
    fn a_stray_lead_byte_does_not_swallow_the_keys_after_it() {
        assert_eq!(
            keys(&[b"\xe9 q"]),
            [Key::Char(' '), Key::Char('q')],
            "Latin-1 e-acute"
        );
        assert_eq!(keys(&[b"\xe2q"]), [Key::Char('q')]);
        assert_eq!(keys(&[b"\xe2", b"q"]), [Key::Char('q')], "across reads");
        assert_eq!(keys(&[b"\xf0\x9f", b"s"]), [Key::Char('s')]);
        assert_eq!(keys(&[b"\xff\xfeq"]), [Key::Char('q')]);
        // A character split across reads is still one.
        assert_eq!(keys(&[b"\xc3", b"\xa9q"]), [Key::Char('é'), Key::Char('q')]);
        assert_eq!(keys(&["é€".as_bytes()]), [Key::Char('é'), Key::Char('€')]);
    }

    #[test]
    fn an_arrow_split_across_a_zero_timeout_poll_is_not_esc() {
        use At::*;
        // The frame loop polls with a zero timeout between reads: the
        // ESC that ended one read must survive it.
        assert_eq!(
            timed(&[Read(0, b"\x1b"), Timeout(0), Timeout(3), Read(4, b"[D")]),
            [Key::Left]
        );
        // Long enough alone, it is the Esc key, once.
        assert_eq!(
            timed(&[Read(0, b"\x1b"), Timeout(10), Timeout(50), Timeout(90)]),
            [Key::Esc]
        );
        // The wait counts from the ESC, not from a later part of the
        // sequence: at 60 ms the unfinished one is dropped.
        assert_eq!(
            timed(&[Read(0, b"\x1b"), Read(30, b"["), Timeout(60), Read(61, b"A")]),
            [Key::Char('A')]
        );
        // After an Esc, a new ESC waits afresh.
        assert_eq!(
            timed(&[
                Read(0, b"\x1b"),
                Timeout(60),
                Read(100, b"\x1b"),
                Timeout(101),
                Read(102, b"OA")
            ]),
            [Key::Esc, Key::Up]
        );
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
        // Alt+q (and Alt+s) is no key, not Esc then q.
        assert_eq!(keys(&[b"\x1bq"]), []);
        assert_eq!(keys(&[b"\x1bsq"]), [Key::Char('q')]);
        // Esc then Esc, or Esc then a control: the first is the Esc key.
        assert_eq!(keys(&[b"\x1b\x1b"]), [Key::Esc, Key::Esc]);
        assert_eq!(keys(&[b"\x1b\x03"]), [Key::Esc, Key::CtrlC]);
        assert_eq!(keys(&[b"\x1a"]), [Key::CtrlZ]);
        assert_eq!(keys(&[b"\x0c"]), [Key::CtrlL]);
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
