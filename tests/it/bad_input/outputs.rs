//! Outputs that cannot be written are refused, and leave nothing behind.

use super::*;

/// `--out` naming a folder is refused with one line naming it, and nothing
/// is left beside it (a `.x.png.NNNN.partial` once was).
#[test]
fn out_that_is_a_directory_leaves_nothing_behind() {
    let test = "out_is_a_directory";
    let folder = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bad_input").join(test).join("x.png");
    let run = render_with(test, "x.png", &["--scene", "assets/scenes/harbor.toml", "--size", "64x48"], |_| {
        std::fs::create_dir_all(&folder).expect("x.png as a folder");
    });
    let context = run.context();
    assert_eq!(run.output.status.code(), Some(1), "wrong exit code\n{context}");
    let last = run.stderr().lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("").to_string();
    assert!(last.starts_with("waterline: error:") && last.contains("x.png"), "{context}");
    assert!(last.contains("is a directory"), "{context}");
    let left: Vec<String> = std::fs::read_dir(&run.dir)
        .expect("the test folder")
        .map(|e| e.expect("an entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["x.png"], "{context}");
    assert_eq!(std::fs::read_dir(&folder).expect("x.png").count(), 0, "{context}");
}
