//! Programs from outside cargo that some tests run (Blender, GNU parallel,
//! POV-Ray's include files, a browser). On a machine with only Rust such a
//! test skips with one line naming the program and the Debian package that
//! brings it; with `BLOBTREE_REQUIRE_TOOLS=1` (which `.ci/run` sets, after
//! installing them) a missing one fails the test, so CI never skips
//! silently.

use std::path::Path;

/// The environment variable that turns a skip into a failure.
pub const REQUIRE_VAR: &str = "BLOBTREE_REQUIRE_TOOLS";

/// What a test does about a program it needs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Need {
    /// It is there: run the test.
    Run,
    /// It is missing and not required: skip, printing this line.
    Skip(String),
    /// It is missing and required: fail with this message.
    Fail(String),
}

/// The rule itself, apart from the machine: `found` says whether the
/// program is there, `required` whether [`REQUIRE_VAR`] is set.
pub fn decide(what: &str, package: &str, found: bool, required: bool) -> Need {
    if found {
        Need::Run
    } else if required {
        Need::Fail(format!(
            "{what} is not installed (Debian package `{package}`), and {REQUIRE_VAR}=1 requires it"
        ))
    } else {
        Need::Skip(format!(
            "skipped: {what} is not installed (Debian package `{package}`)"
        ))
    }
}

/// Whether [`REQUIRE_VAR`] is set to anything but `0` or empty.
pub fn required() -> bool {
    std::env::var(REQUIRE_VAR).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Whether `program` is an executable file on `PATH`.
pub fn on_path(program: &str) -> bool {
    let Some(path) = std::env::var_os("PATH") else {
        return false;
    };
    std::env::split_paths(&path).any(|dir| is_executable(&dir.join(program)))
}

fn is_executable(p: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        p.metadata()
            .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    }
    #[cfg(not(unix))]
    {
        p.is_file()
    }
}

/// Applies the rule: true to run the test, false (after writing the skip
/// line to `log`) to return from it at once; panics when the program is
/// required.
fn apply(need: Need, log: &mut dyn std::io::Write) -> bool {
    match need {
        Need::Run => true,
        Need::Skip(line) => {
            let _ = writeln!(log, "{line}");
            false
        }
        Need::Fail(msg) => panic!("{msg}"),
    }
}

/// Where skip lines go: the stderr stream itself, since the test harness
/// captures `eprintln!` of a passing test and a skip must be seen.
fn skip_log() -> std::io::Stderr {
    std::io::stderr()
}

/// Whether a test that runs `program` (from Debian's `package`) may go on:
/// `if !blobtree_testing::tools::program("blender", "blender python3-numpy") { return; }`
pub fn program(program: &str, package: &str) -> bool {
    apply(
        decide(program, package, on_path(program), required()),
        &mut skip_log(),
    )
}

/// The same for a file a package installs, such as POV-Ray's include
/// files (`what` names it in the skip line).
pub fn file(path: &Path, what: &str, package: &str) -> bool {
    apply(
        decide(what, package, path.is_file(), required()),
        &mut skip_log(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_program_skips_unless_required() {
        assert_eq!(decide("blender", "blender", true, false), Need::Run);
        assert_eq!(decide("blender", "blender", true, true), Need::Run);
        let Need::Skip(line) = decide("parallel", "parallel", false, false) else {
            panic!("a missing program skips");
        };
        assert_eq!(
            line,
            "skipped: parallel is not installed (Debian package `parallel`)"
        );
        assert!(!line.contains('\n'));
        let Need::Fail(msg) = decide("parallel", "parallel", false, true) else {
            panic!("a required program fails");
        };
        assert!(msg.contains("parallel") && msg.contains(REQUIRE_VAR));
    }

    #[test]
    fn the_path_is_searched_for_executables() {
        assert!(on_path("sh"), "every unix has sh on PATH");
        assert!(!on_path("blobtree-no-such-program-7f3a"));
    }

    #[test]
    #[should_panic(expected = "requires it")]
    fn a_required_missing_program_fails_the_test() {
        apply(decide("nothing", "nothing", false, true), &mut Vec::new());
    }

    #[test]
    fn a_skipped_program_returns_false_and_says_so_once() {
        let mut log = Vec::new();
        assert!(!apply(
            decide("parallel", "parallel", false, false),
            &mut log
        ));
        assert_eq!(
            String::from_utf8(log).unwrap(),
            "skipped: parallel is not installed (Debian package `parallel`)\n"
        );
        let mut log = Vec::new();
        assert!(apply(decide("sh", "dash", true, false), &mut log));
        assert!(log.is_empty());
    }
}
