//! The command-line program: the paper's elevator file prints the paper's trace on both
//! backends, the control-loop example replans after its event on both; errors exit non-zero
//! with a message.

use std::process::Command;

fn golog(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_golog"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the golog binary runs")
}

/// A new scratch folder for one test (the test removes it).
fn scratch_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("golog-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

const TRACE: &str = "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open";

#[test]
fn run_prints_the_elevator_trace_on_both_backends() {
    for backend in ["native", "reference"] {
        let out = golog(&[
            "examples/elevator.lua",
            "--run",
            "proc_control",
            "--backend",
            backend,
        ]);
        assert!(
            out.status.success(),
            "{backend}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        let mut lines = stdout.lines();
        assert_eq!(lines.next(), Some(TRACE), "{backend}");
        assert_eq!(lines.next(), Some("failure: false"), "{backend}");
        assert!(
            lines.next().is_some_and(|l| l.starts_with("time: ")),
            "{backend}"
        );
    }
}

/// `examples/control_loop.expected`, what `examples/control_loop.lua` prints: the plan from S0
/// (the paper's trace), the first four actions performed (floor 3 served), then `push(1)`,
/// after which the buttons still on are 5 and 1, in that order (`on.push` appends): from floor
/// 3, `while some n on(n)` serves 5 (up), then 1 (down), then parks at 0. Worked out from SPEC
/// §14's program, not taken from a run; `scripts/test-all.sh` compares the stock hosts' output
/// with the same file.
const CONTROL_LOOP: &str = include_str!("../examples/control_loop.expected");

#[test]
fn the_control_loop_example_replans_after_its_event_on_both_backends() {
    for backend in ["native", "reference"] {
        let out = golog(&["examples/control_loop.lua", "--backend", backend]);
        assert!(
            out.status.success(),
            "{backend}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(stdout, CONTROL_LOOP, "{backend}");
    }
}

#[test]
fn all_counts_the_executions() {
    let out = golog(&["examples/elevator.lua", "--run", "proc_control", "--all"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("executions: 2\n"));
}

#[test]
fn errors_exit_non_zero_with_a_golog_message() {
    let out = golog(&["examples/elevator.lua", "--run", "nosuch"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("golog: program[1]: unknown statement 'nosuch'"),
        "{stderr}"
    );
    let out = golog(&["no/such/file.lua"]);
    assert!(!out.status.success());
}

#[test]
fn help_prints_the_usage_on_stdout_and_succeeds() {
    for flag in ["--help", "-h"] {
        let out = golog(&[flag]);
        assert!(out.status.success(), "{flag}");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.starts_with("usage: golog FILE.lua"),
            "{flag}: {stdout}"
        );
        assert!(stdout.contains("--backend native|reference"), "{stdout}");
        assert!(out.stderr.is_empty(), "{flag}");
    }
}

#[test]
fn bad_arguments_say_what_is_wrong_and_exit_non_zero() {
    let cases: [(&[&str], &str); 6] = [
        (&[], "golog: no FILE.lua given"),
        (
            &["--backend", "fast", "examples/elevator.lua"],
            "golog: --backend must be native or reference, got 'fast'",
        ),
        (
            &["examples/elevator.lua", "--backend"],
            "golog: --backend needs native or reference",
        ),
        (
            &["examples/elevator.lua", "--run"],
            "golog: --run needs a procedure or action name",
        ),
        (
            &["examples/elevator.lua", "examples/control_loop.lua"],
            "golog: one FILE.lua only, got 'examples/control_loop.lua' too",
        ),
        (
            &["examples/elevator.lua", "--fast"],
            "golog: unknown option '--fast'",
        ),
    ];
    for (args, wanted) in cases {
        let out = golog(args);
        assert!(!out.status.success(), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.starts_with(wanted), "{args:?}: {stderr}");
        assert!(
            stderr.contains("\nusage: golog FILE.lua"),
            "{args:?}: {stderr}"
        );
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

/// A domain whose names are not UTF-8 (Latin-1 `caf\xe9`, `s\xe9rvir`) runs on both backends,
/// and the program prints its trace's bytes as they are; it used to fail converting the
/// trace to a Rust `String`.
#[test]
fn a_domain_in_latin1_runs_and_prints_its_trace() {
    let dir = scratch_dir("latin1");
    let file = dir.join("latin1.lua");
    std::fs::write(
        &file,
        b"D_fluents = Set{\"caf\xe9\"}\nD_act = Set{\"s\xe9rvir\"}\nD_proc = Set{\"proc_main\"}\n\
          _G[\"caf\xe9\"] = {arity = 1, initially = {{1}}}\n\
          _G[\"s\xe9rvir\"] = {Poss = function(x) return x ~= \"\" end}\n\
          proc_main = {{}, {{\"s\xe9rvir\", {\"\xe9t\xe9\"}}}}\n",
    )
    .expect("the domain file is written");
    let path = file.to_str().expect("a UTF-8 temp path");
    let expected: &[u8] = b"s\xe9rvir(\xe9t\xe9)\nfailure: false\n";
    for backend in ["native", "reference"] {
        let out = golog(&[path, "--run", "proc_main", "--backend", backend]);
        assert!(
            out.status.success(),
            "{backend}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            out.stdout.starts_with(expected),
            "{backend}: {:?}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Arguments that are not UTF-8 (a Latin-1 file name `caf\xe9.lua`, an action named
/// `s\xe9rvir` given to `--run`) are taken as the bytes they are, on both backends; reading
/// them as Rust `String`s made the program panic (exit status 101). A bad option that is not
/// UTF-8 is named in a message, with U+FFFD for its bad byte.
#[cfg(unix)]
#[test]
fn arguments_that_are_not_utf8_are_taken_as_bytes() {
    use std::ffi::OsStr;
    use std::os::unix::ffi::OsStrExt;
    let dir = scratch_dir("args");
    let file = dir.join(OsStr::from_bytes(b"caf\xe9.lua"));
    std::fs::write(
        &file,
        b"D_fluents = Set{}\nD_act = Set{\"s\xe9rvir\"}\nD_proc = Set{}\n\
          _G[\"s\xe9rvir\"] = {Poss = function() return true end}\n",
    )
    .expect("the domain file is written");
    let run = |args: &[&OsStr]| {
        Command::new(env!("CARGO_BIN_EXE_golog"))
            .args(args)
            .output()
            .expect("the golog binary runs")
    };
    let name = OsStr::from_bytes(b"s\xe9rvir");
    for backend in ["native", "reference"] {
        let out = run(&[
            file.as_os_str(),
            OsStr::new("--run"),
            name,
            OsStr::new("--backend"),
            OsStr::new(backend),
        ]);
        assert!(
            out.status.success(),
            "{backend}: {:?} {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            out.stdout.starts_with(b"s\xe9rvir\nfailure: false\n"),
            "{backend}: {:?}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
    let out = run(&[file.as_os_str(), OsStr::from_bytes(b"--\xe9")]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("golog: unknown option '--\u{FFFD}'\nusage: golog FILE.lua"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An error message keeps the bytes of the names it quotes (an axiom's own message naming a
/// Latin-1 action), on both backends, with or without `--all`; they used to come back with
/// U+FFFD in place of each bad byte. An error value that is not a string is shown as `lua.c`
/// shows it.
#[test]
fn error_messages_keep_their_bytes() {
    let dir = scratch_dir("errors");
    let domain = dir.join("latin1.lua");
    std::fs::write(
        &domain,
        b"D_fluents = Set{}\nD_act = Set{\"go\"}\nD_proc = Set{\"proc_main\"}\n\
          go = {Poss = function() error(\"caf\xe9 closed\", 0) end}\n\
          proc_main = {{}, {{\"go\", {}}}}\n",
    )
    .expect("the domain file is written");
    let table_error = dir.join("table_error.lua");
    std::fs::write(&table_error, b"error({})\n").expect("the file is written");
    let path = |p: &std::path::Path| p.to_str().expect("a UTF-8 temp path").to_string();
    let (domain, table_error) = (path(&domain), path(&table_error));
    for backend in ["native", "reference"] {
        for all in [false, true] {
            let mut args = vec![&domain[..], "--run", "proc_main", "--backend", backend];
            if all {
                args.push("--all");
            }
            let out = golog(&args);
            assert_eq!(out.status.code(), Some(1), "{args:?}");
            assert_eq!(
                out.stderr,
                b"golog: go.Poss(): caf\xe9 closed\n",
                "{args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let out = golog(&[&table_error, "--backend", backend]);
        assert_eq!(out.status.code(), Some(1), "{backend}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr),
            "golog: (error object is a table value)\n",
            "{backend}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Output that cannot be written (stdout on `/dev/full`) is an error with a message and exit
/// status 1, for the help, a trace and a count; `println!` panicked there (exit status 101).
#[cfg(target_os = "linux")]
#[test]
fn output_that_cannot_be_written_is_an_error_not_a_panic() {
    let cases: [&[&str]; 3] = [
        &["--help"],
        &["examples/elevator.lua", "--run", "proc_control"],
        &["examples/elevator.lua", "--run", "proc_control", "--all"],
    ];
    for args in cases {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full opens");
        let out = Command::new(env!("CARGO_BIN_EXE_golog"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(full)
            .output()
            .expect("the golog binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("golog: cannot write the output: "),
            "{args:?}: {stderr}"
        );
    }
}
