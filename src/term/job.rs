//! Job control: whether a stopped session could be continued.
//!
//! Input: the process table as `/proc/PID/stat` shows it (parent, process
//! group, session and controlling terminal of each process). Output:
//! whether our process group is orphaned. A group is orphaned when no
//! member's parent is in another group of the same session: then no
//! job-control shell is there to `fg` it, and a session that stopped would
//! stay stopped for good. The session stops its whole group when it is not
//! ([`super::guard::suspend`]), as the terminal's Ctrl-Z would.
//!
//! On Linux every number comes from `/proc`, none from `getpgid`/`getsid`,
//! so all of them are counted in one PID namespace. In a container or
//! under `unshare --pid`, a process group or session whose leader lives
//! outside that namespace reads as 0 (rustix's wrappers assert non-zero
//! and would panic). A 0 says nothing about which group or session it is,
//! so two processes are taken to share a session only when their session
//! numbers are equal and not 0, or both 0 with the same controlling
//! terminal (a terminal belongs to one session at most). A shell started by
//! `unshare --pid --fork bash` still resumes its jobs that way. Two groups
//! that both read 0 are taken as one only to walk on up, never to answer
//! yes. Every step of the walk must be in our session, and the answer is
//! yes only at a parent in another group of our session: whichever process
//! of the chain first left our group has its parent there, so the answer
//! holds even if a 0 hid where that was, and even where a process was
//! reparented (to a namespace's init or a subreaper). A parent that is not
//! seen (0) or not readable answers "orphaned", which only makes Ctrl-Z do
//! nothing: the safe side. Without `/proc` (other Unixes, which have no
//! PID namespaces) the system calls give the ids.
//! Cost: one small file read per ancestor, only when Ctrl-Z is pressed.

/// One process's parent, process group, session and controlling terminal
/// (0: not visible in the namespace that `/proc` counts in, or none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ids {
    /// The parent's process ID.
    pub parent: i32,
    /// The process group ID.
    pub group: i32,
    /// The session ID.
    pub session: i32,
    /// The controlling terminal's device number (0: none, or not known).
    pub tty: i32,
}

/// Ancestors walked before giving up (a loop in a corrupt table ends).
const MAX_DEPTH: usize = 64;

/// Reads `/proc/<pid>/stat` (`pid` is a number or `self`).
#[cfg(any(target_os = "linux", target_os = "android"))]
#[must_use]
pub fn read(pid: &str) -> Option<Ids> {
    parse(&std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?)
}

/// Parses a `/proc/PID/stat` line: after the command name, which ends at
/// the last `)` (the name may hold spaces and parentheses), come the state,
/// the parent, the group, the session and the terminal.
#[must_use]
pub fn parse(stat: &str) -> Option<Ids> {
    let mut fields = stat[stat.rfind(')')? + 1..].split_whitespace().skip(1);
    let mut next = || fields.next()?.parse::<i32>().ok();
    Some(Ids {
        parent: next()?,
        group: next()?,
        session: next()?,
        tty: next()?,
    })
}

/// Whether our process group is not orphaned, in this machine's table.
#[cfg(any(target_os = "linux", target_os = "android"))]
#[must_use]
pub fn resumable() -> bool {
    read("self").is_some_and(|me| resumable_in(me, |pid| read(&pid.to_string())))
}

/// Whether our process group is not orphaned. Without `/proc` (and
/// without PID namespaces, so no id reads 0), from the system calls, which
/// do not give a process's parent: the walk ends at our parent (a shell
/// that runs us as a job: the common case).
#[cfg(not(any(target_os = "linux", target_os = "android")))]
#[must_use]
pub fn resumable() -> bool {
    use rustix::process::{Pid, getpgid, getppid, getsid};
    let raw = |pid: Pid| pid.as_raw_nonzero().get();
    let lookup = |pid: i32| {
        let pid = Pid::from_raw(pid)?;
        Some(Ids {
            parent: 0,
            group: raw(getpgid(Some(pid)).ok()?),
            session: raw(getsid(Some(pid)).ok()?),
            tty: 0,
        })
    };
    let me = || {
        Some(Ids {
            parent: raw(getppid()?),
            ..lookup(raw(rustix::process::getpid()))?
        })
    };
    me().is_some_and(|me| resumable_in(me, lookup))
}

/// Whether `p` is certainly in `me`'s session: the same session number, not
/// 0, or both 0 with the same controlling terminal.
fn same_session(me: Ids, p: Ids) -> bool {
    if me.session != 0 {
        p.session == me.session
    } else {
        p.session == 0 && me.tty != 0 && p.tty == me.tty
    }
}

/// Whether the group of the process `me` is not orphaned, with `lookup`
/// giving any process's ids: walk up through ancestors in our session and
/// group; the first in our session but another group says yes, and the
/// first outside our session says no.
#[must_use]
pub fn resumable_in(me: Ids, lookup: impl Fn(i32) -> Option<Ids>) -> bool {
    let mut pid = me.parent;
    for _ in 0..MAX_DEPTH {
        let Some(p) = (pid > 0).then(|| lookup(pid)).flatten() else {
            return false;
        };
        if !same_session(me, p) {
            return false;
        }
        if p.group != me.group {
            return true;
        }
        pid = p.parent;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A process's ids, on terminal 34816 (`/dev/pts/0`).
    fn ids(parent: i32, group: i32, session: i32) -> Ids {
        on(parent, group, session, 34816)
    }

    /// A process's ids on terminal `tty`.
    fn on(parent: i32, group: i32, session: i32, tty: i32) -> Ids {
        Ids {
            parent,
            group,
            session,
            tty,
        }
    }

    /// A process table: (pid, ids).
    fn table(rows: &[(i32, Ids)]) -> impl Fn(i32) -> Option<Ids> + '_ {
        move |pid| rows.iter().find(|(p, _)| *p == pid).map(|(_, i)| *i)
    }

    #[test]
    fn parses_a_name_with_spaces_and_parentheses() {
        let stat = "4242 (a b) c)) S 17 4242 9 34816 4242 4194560 100 0";
        assert_eq!(parse(stat), Some(ids(17, 4242, 9)));
        assert_eq!(parse("4242 (x) S 17 4242 9"), None, "too few fields");
        assert_eq!(parse("no parenthesis"), None);
        assert_eq!(parse("1 (x) S - 1 1 0"), None, "not a number");
    }

    #[cfg(any(target_os = "linux", target_os = "android"))]
    #[test]
    fn reads_this_process() {
        let me = read("self").expect("/proc/self/stat");
        assert_eq!(
            u32::try_from(me.parent).ok(),
            Some(std::os::unix::process::parent_id())
        );
        assert!(me.group >= 0 && me.session >= 0, "{me:?}");
    }

    #[test]
    fn a_job_control_shell_in_the_session_can_resume() {
        // bash (10, its own group 10, session 10) runs cellrast in group 20.
        let rows = [(10, ids(1, 10, 10))];
        assert!(resumable_in(ids(10, 20, 10), table(&rows)));
        // Through a wrapper in our group: `sh -c 'cellrast; echo'` as one
        // job (the wrapper is stopped with us).
        let rows = [(21, ids(10, 20, 10)), (10, ids(1, 10, 10))];
        assert!(resumable_in(ids(21, 20, 10), table(&rows)));
    }

    #[test]
    fn orphaned_groups_cannot() {
        // `script`'s child: the session leader's group is ours, and its
        // parent is in another session.
        let rows = [(30, ids(5, 30, 30)), (5, on(1, 5, 5, 0))];
        assert!(!resumable_in(ids(30, 30, 30), table(&rows)));
        // Our parent is gone (reparented to init, in another session).
        assert!(!resumable_in(ids(1, 40, 40), table(&[(1, on(0, 1, 1, 0))])));
        // An unreadable ancestor.
        assert!(!resumable_in(ids(99, 40, 40), table(&[])));
    }

    /// What CI's container showed: under a PID namespace, groups and
    /// sessions led from outside it read as 0.
    #[test]
    fn ids_outside_our_namespace() {
        // `unshare --pid --fork bash -i`: the shell is PID 1 in its own
        // group, the session's leader is outside; the shell and we are on
        // one terminal, so in one session. The shell can resume us.
        let rows = [(1, ids(0, 1, 0))];
        assert!(resumable_in(ids(1, 20, 0), table(&rows)));
        // Our group is led from outside, as is our parent's: walked on up.
        let rows = [(5, ids(1, 0, 0)), (1, ids(0, 1, 0))];
        assert!(resumable_in(ids(5, 0, 0), table(&rows)));
        // The parent is not seen (getppid gives 0): nothing to go on.
        assert!(!resumable_in(ids(0, 20, 20), table(&[(0, ids(1, 1, 20))])));
        let rows = [(5, ids(0, 0, 0))];
        assert!(!resumable_in(ids(5, 0, 0), table(&rows)));
        // `script`'s child under the namespace: its own session, seen; the
        // parent's session is led from outside, so not ours.
        let rows = [(30, ids(5, 30, 30)), (5, ids(1, 0, 0))];
        assert!(!resumable_in(ids(30, 30, 30), table(&rows)));
    }

    /// Both sessions read 0, but they are two: cellrast, entered into the
    /// namespace from another terminal (`nsenter`) and reparented to the
    /// namespace's init when its parent died. The init's shell cannot
    /// resume it; the terminals tell the sessions apart.
    #[test]
    fn two_unseen_sessions_are_told_apart_by_their_terminals() {
        let init = on(0, 1, 0, 34816);
        assert!(!resumable_in(on(1, 0, 0, 34817), table(&[(1, init)])));
        // Without a terminal, a 0 matches nothing.
        assert!(!resumable_in(on(1, 0, 0, 0), table(&[(1, on(0, 1, 0, 0))])));
        // A step through a process of another session ends the walk, even
        // when its group reads as ours.
        let rows = [(7, on(1, 0, 0, 34817)), (1, init)];
        assert!(!resumable_in(on(7, 0, 0, 34816), table(&rows)));
    }

    #[test]
    fn a_loop_in_the_table_ends() {
        let rows = [(10, ids(11, 20, 20)), (11, ids(10, 20, 20))];
        assert!(!resumable_in(ids(10, 20, 20), table(&rows)));
    }
}
