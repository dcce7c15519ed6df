//! Job control: whether a stopped session could be continued.
//!
//! Input: the process table as `/proc/PID/stat` shows it (parent, process
//! group, session of each process). Output: whether our process group is
//! orphaned. A group is orphaned when no member's parent is in another
//! group of the same session: then no job-control shell is there to `fg`
//! it, and a session that stopped would stay stopped for good.
//!
//! On Linux every number comes from `/proc`, none from `getpgid`/`getsid`, so all of
//! them are counted in one PID namespace. In a container or under
//! `unshare --pid`, a process group or session whose leader lives outside
//! that namespace reads as 0 (rustix's wrappers assert non-zero and
//! would panic). Such a 0 is still compared as a number, which is right
//! along a parent chain: from inside, an unseen group or session can only
//! be inherited (the ones a process makes are seen, it cannot name unseen
//! ones), so a parent and child that both read 0 share it. So a shell
//! started by `unshare --pid --fork bash` still resumes its jobs. A
//! parent that is not seen (0) or not readable answers "orphaned", which
//! only makes Ctrl-Z do nothing: the safe side. Without `/proc` (other
//! Unixes, which have no PID namespaces) the system calls give the ids.
//! Cost: one small file read per ancestor, only when Ctrl-Z is pressed.

/// One process's parent, process group and session (0: not visible in
/// the namespace that `/proc` counts in).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ids {
    /// The parent's process ID.
    pub parent: i32,
    /// The process group ID.
    pub group: i32,
    /// The session ID.
    pub session: i32,
}

/// Ancestors walked before giving up (a loop in a corrupt table ends).
const MAX_DEPTH: usize = 64;

/// Reads `/proc/<pid>/stat` (`pid` is a number or `self`).
#[cfg(target_os = "linux")]
#[must_use]
pub fn read(pid: &str) -> Option<Ids> {
    parse(&std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?)
}

/// Parses a `/proc/PID/stat` line: after the command name, which ends at
/// the last `)` (the name may hold spaces and parentheses), come the state,
/// the parent, the group and the session.
#[must_use]
pub fn parse(stat: &str) -> Option<Ids> {
    let mut fields = stat[stat.rfind(')')? + 1..].split_whitespace().skip(1);
    let mut next = || fields.next()?.parse::<i32>().ok();
    Some(Ids {
        parent: next()?,
        group: next()?,
        session: next()?,
    })
}

/// Whether our process group is not orphaned, in this machine's table.
#[cfg(target_os = "linux")]
#[must_use]
pub fn resumable() -> bool {
    read("self").is_some_and(|me| resumable_in(me, |pid| read(&pid.to_string())))
}

/// Whether our process group is not orphaned. Without `/proc` (and
/// without PID namespaces), from the system calls, which do not give a
/// process's parent: the walk ends at our parent (a shell that runs us as
/// a job: the common case).
#[cfg(not(target_os = "linux"))]
#[must_use]
pub fn resumable() -> bool {
    use rustix::process::{Pid, getpgid, getpgrp, getppid, getsid};
    let raw = |pid: Pid| pid.as_raw_nonzero().get();
    let lookup = |pid: i32| {
        let pid = Pid::from_raw(pid)?;
        Some(Ids {
            parent: 0,
            group: raw(getpgid(Some(pid)).ok()?),
            session: raw(getsid(Some(pid)).ok()?),
        })
    };
    let me = || {
        Some(Ids {
            parent: raw(getppid()?),
            group: raw(getpgrp()),
            session: raw(getsid(None).ok()?),
        })
    };
    me().is_some_and(|me| resumable_in(me, lookup))
}

/// Whether the group of the process `me` is not orphaned, with `lookup`
/// giving any process's ids: walk up through ancestors in our group; the
/// first outside it decides, by being in our session.
#[must_use]
pub fn resumable_in(me: Ids, lookup: impl Fn(i32) -> Option<Ids>) -> bool {
    let mut pid = me.parent;
    for _ in 0..MAX_DEPTH {
        let Some(p) = (pid > 0).then(|| lookup(pid)).flatten() else {
            return false;
        };
        if p.group != me.group {
            return p.session == me.session;
        }
        pid = p.parent;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(parent: i32, group: i32, session: i32) -> Ids {
        Ids {
            parent,
            group,
            session,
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
        assert_eq!(parse("4242 (x) S 17 4242"), None, "too few fields");
        assert_eq!(parse("no parenthesis"), None);
        assert_eq!(parse("1 (x) S - 1 1"), None, "not a number");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn reads_this_process() {
        let me = read("self").expect("/proc/self/stat");
        assert!(me.parent >= 0 && me.group >= 0 && me.session >= 0, "{me:?}");
    }

    #[test]
    fn a_job_control_shell_in_the_session_can_resume() {
        // bash (10, its own group 10, session 10) runs cellrast in group 20.
        let rows = [(10, ids(1, 10, 10))];
        assert!(resumable_in(ids(10, 20, 10), table(&rows)));
        // Through a wrapper in our group: `sh -c cellrast` as one job.
        let rows = [(21, ids(10, 20, 10)), (10, ids(1, 10, 10))];
        assert!(resumable_in(ids(21, 20, 10), table(&rows)));
    }

    #[test]
    fn orphaned_groups_cannot() {
        // `script`'s child: the session leader's group is ours, and its
        // parent is in another session.
        let rows = [(30, ids(5, 30, 30)), (5, ids(1, 5, 5))];
        assert!(!resumable_in(ids(30, 30, 30), table(&rows)));
        // Our parent is gone (reparented to init, in another session).
        assert!(!resumable_in(ids(1, 40, 40), table(&[(1, ids(0, 1, 1))])));
        // An unreadable ancestor.
        assert!(!resumable_in(ids(99, 40, 40), table(&[])));
    }

    /// What CI's container showed: under a PID namespace, groups and
    /// sessions led from outside it read as 0.
    #[test]
    fn ids_outside_our_namespace() {
        // `unshare --pid --fork bash -i`: the shell is PID 1 in its own
        // group, the session's leader is outside. The shell can resume us.
        let rows = [(1, ids(0, 1, 0))];
        assert!(resumable_in(ids(1, 20, 0), table(&rows)));
        // Our group is led from outside, as is our parent's: one group
        // (it can only have been inherited), so the walk goes on up.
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

    #[test]
    fn a_loop_in_the_table_ends() {
        let rows = [(10, ids(11, 20, 20)), (11, ids(10, 20, 20))];
        assert!(!resumable_in(ids(10, 20, 20), table(&rows)));
    }
}
