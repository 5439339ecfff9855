//! The binary's outputs: a closed stdout pipe, output paths checked before the
//! solve (an error writes nothing), and a solver failure's short report.

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use support::spanrod;

fn example(name: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("examples")
        .join(name)
}

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spanrod-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The entries of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs spanrod in `dir` with stdout a pipe whose reader is closed before the
/// first line is written (`spanrod solve X | head -0`).
fn with_closed_stdout(dir: &Path, args: &[&str]) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

#[test]
fn a_closed_stdout_pipe_ends_the_output_quietly() {
    let dir = scratch("pipe");
    let scene = example("landing_string.toml");
    let scene = scene.to_str().unwrap();
    for args in [
        vec!["solve", scene, "--json", "out.json"],
        vec![
            "sweep",
            scene,
            "--vary",
            "ends.p0.position.0=0:20:5",
            "--csv",
            "out.csv",
        ],
    ] {
        let out = with_closed_stdout(&dir, &args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?}: stderr {err:?}");
    }
    // The files asked for are written all the same.
    assert_eq!(entries(&dir), ["out.csv", "out.json"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A message to a closed stderr is dropped: the exit status stays the run's.
#[test]
fn a_closed_stderr_pipe_keeps_the_exit_status() {
    let dir = scratch("stderr");
    let mut child = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .current_dir(&dir)
        .args(["solve", "no-such-scene.toml"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_output_path_fails_before_the_solve_and_writes_nothing() {
    let dir = scratch("paths");
    let scene = example("cantilever.toml");
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
            .current_dir(&dir)
            .args(args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?} exited 0");
        // Nothing solved: no summary on stdout.
        assert!(
            out.stdout.is_empty(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(
            entries(&dir).is_empty(),
            "{args:?} wrote {:?}",
            entries(&dir)
        );
        stderr(&out)
    };
    let scene = scene.to_str().unwrap();
    let err = run(&[
        "solve",
        scene,
        "--json",
        "ok.json",
        "--csv",
        "missing/x.csv",
        "--plots",
        "plots",
    ]);
    assert!(
        err.contains("--csv missing/x.csv: the directory missing does not exist"),
        "{err}"
    );
    let err = run(&[
        "sweep",
        scene,
        "--vary",
        "rod.length=5:10:1",
        "--csv",
        "nodir/x.csv",
    ]);
    assert!(
        err.contains("--csv nodir/x.csv: the directory nodir does not exist"),
        "{err}"
    );
    let err = run(&["solve", scene, "--json", "same.out", "--csv", "./same.out"]);
    assert!(
        err.contains("--json same.out and --csv ./same.out: the same file"),
        "{err}"
    );
    let err = run(&[
        "sweep",
        scene,
        "--vary",
        "rod.length=5:10:1",
        "--csv",
        "p.svg",
        "--plot",
        "p.svg",
    ]);
    assert!(
        err.contains("--csv p.svg and --plot p.svg: the same file"),
        "{err}"
    );
    let err = run(&["solve", scene, "--vtk", "."]);
    assert!(err.contains("--vtk .: is a directory"), "{err}");

    // An output over a plot of --plots, and over the scene itself.
    std::fs::create_dir(dir.join("plots")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .current_dir(&dir)
        .args([
            "solve",
            scene,
            "--json",
            "plots/shape.svg",
            "--plots",
            "plots",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        stderr(&out)
            .contains("--json plots/shape.svg and --plots plots (its shape.svg): the same file"),
        "{}",
        stderr(&out)
    );
    assert!(entries(&dir.join("plots")).is_empty());
    std::fs::remove_dir(dir.join("plots")).unwrap();
    let copy = dir.join("scene.toml");
    std::fs::copy(scene, &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .current_dir(&dir)
        .args(["solve", "scene.toml", "--csv", "./scene.toml"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("--csv ./scene.toml: is the scene file"),
        "{}",
        stderr(&out)
    );
    assert_eq!(std::fs::read(&copy).unwrap(), before);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `bcs --check --json` checks its path before the 729 solves.
#[test]
fn bcs_checks_its_json_path_first() {
    let dir = scratch("bcs");
    let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .current_dir(&dir)
        .args(["bcs", "--check", "--json", "nodir/bcs.json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(
        stderr(&out).contains("--json nodir/bcs.json: the directory nodir does not exist"),
        "{}",
        stderr(&out)
    );
    assert!(entries(&dir).is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn good_output_paths_are_all_written_and_no_temporary_file_is_left() {
    let dir = scratch("written");
    let scene = example("cantilever.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .current_dir(&dir)
        .arg("solve")
        .arg(&scene)
        .args([
            "--json",
            "r.json",
            "--csv",
            "r.csv",
            "--vtk",
            "r.vtk",
            "--plots",
            "new/plots",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(entries(&dir), ["new", "r.csv", "r.json", "r.vtk"]);
    assert_eq!(entries(&dir.join("new/plots")).len(), 8);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(stdout.matches("\nwrote      ").count(), 11, "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Young's modulus typed in GPa: the solve fails; the report is a few lines
/// with a hint, the history comes with --verbose, and no file is written.
#[test]
fn a_solver_failure_prints_a_summary_and_a_hint() {
    let dir = scratch("failure");
    let text = std::fs::read_to_string(example("landing_string.toml"))
        .unwrap()
        .replace("youngs_modulus = 2.07e11", "youngs_modulus = 207");
    let scene = dir.join("gpa.toml");
    std::fs::write(&scene, text).unwrap();
    let json = dir.join("out.json");
    let out = spanrod(&[&"solve", &scene, &"--json", &json]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.lines().count() <= 6, "{err}");
    assert!(
        err.contains("a youngs_modulus of 207 Pa is softer than rubber"),
        "{err}"
    );
    assert!(err.contains("check the units"), "{err}");
    assert!(err.contains("--verbose"), "{err}");
    assert!(!err.contains("\nlambda "), "{err}");
    assert!(!json.exists());
    let out = spanrod(&[&"solve", &scene, &"--verbose"]);
    assert_eq!(out.status.code(), Some(1));
    let verbose = stderr(&out);
    assert!(
        verbose.contains("residual history (scaled):\nlambda 0.0000  residual "),
        "{verbose}"
    );
    assert!(
        verbose.lines().count() > err.lines().count() + 10,
        "{verbose}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two clamped ends 0.96 L apart with no load, on 10 elements: every start's
/// load path creeps or fails (the mesh's own equilibria near large bending);
/// the failure suggests twice the elements, and on 20 it solves (issue #26,
/// item 7).
#[test]
fn a_path_that_creeps_on_a_coarse_mesh_suggests_a_finer_one() {
    let dir = scratch("coarse");
    let text = "[rod]\nlength = 10.0\nelements = 10\n[section]\nbending_stiffness = 1.0\n\
                torsional_stiffness = 0.8\n[ends.p0]\npreset = \"clamped\"\n\
                position = [0.0, 0.0, 0.0]\nattitude = [-0.9028354545400861, 0.37961218604969255, \
                0.014969193710573142, 0.2013917909638449]\n[ends.pl]\npreset = \"clamped\"\n\
                position = [-4.382165153031608, -8.237178736031186, -2.5369649994992387]\n\
                attitude = [-0.5008810713230244, 0.6004279932134555, 0.17422907274306906, \
                0.5985387268732509]\n";
    let scene = dir.join("coarse.toml");
    std::fs::write(&scene, text).unwrap();
    let out = spanrod(&[&"solve", &scene]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("may reach full load on a finer one: the rod has 10 elements, try 20"),
        "{err}"
    );
    std::fs::write(&scene, text.replace("elements = 10", "elements = 20")).unwrap();
    let out = spanrod(&[&"solve", &scene]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A rotational spring acts on a rotation-vector component (at most pi in
/// size), so a 1 N m/rad spring cannot hold 3.5 N m: the failure says so,
/// with the bound (issue #26, item 11).
#[test]
fn a_saturated_rotational_spring_is_named_in_the_failure() {
    let dir = scratch("spring");
    let scene = dir.join("spring.toml");
    std::fs::write(
        &scene,
        r#"
[rod]
length = 1.0
elements = 10
[section]
bending_stiffness = 10.0
torsional_stiffness = 8.0
[ends.p0]
preset = "clamped"
rz = { stiffness = 1.0 }
[ends.pl]
preset = "free"
rz = { moment = 3.5 }
"#,
    )
    .unwrap();
    let out = spanrod(&[&"solve", &scene]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("the rotational spring at ends.p0.rz (k = 1 N m/rad)")
            && err.contains("it holds at most k (pi + |rest|) = 3.1416 N m"),
        "{err}"
    );
    // Within the bound it solves: the spring turns by 3 / 1 rad.
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("3.5", "3.0");
    std::fs::write(&scene, text).unwrap();
    assert_eq!(spanrod(&[&"solve", &scene]).status.code(), Some(0));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A TOML syntax error names its line and column and shows the line, in solve
/// and in sweep (which reads the file itself, to apply --set).
#[test]
fn a_toml_syntax_error_gives_the_line_and_column() {
    let dir = scratch("syntax");
    let scene = dir.join("bad.toml");
    std::fs::write(&scene, "[rod]\nlength = 10 m\nelements = 4\n").unwrap();
    for verb in ["solve", "sweep"] {
        let out = if verb == "solve" {
            spanrod(&[&verb, &scene])
        } else {
            spanrod(&[&verb, &scene, &"--vary", &"rod.length=1:2:1"])
        };
        assert_eq!(out.status.code(), Some(1));
        let err = stderr(&out);
        assert!(
            err.contains("not valid TOML at line 2, column 10: ")
                && err.contains("\n  2 | length = 10 m\n    |          ^"),
            "{verb}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A current without waves is reported as such: the wave period and
/// wavenumber are defaults that load nothing, not a sea state.
#[test]
fn a_sea_without_waves_says_no_waves() {
    let out = spanrod(&[&"solve", &example("riser_current.toml")]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let sea = stdout.lines().find(|l| l.starts_with("sea ")).unwrap();
    assert!(sea.contains("no waves") && !sea.contains("T = "), "{sea}");
}
