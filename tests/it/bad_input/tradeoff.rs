//! `tradeoff`'s options: an unknown method, rays that are not a square, too
//! many flicker frames, an unknown Pareto axis, a `--fit-k` range or split
//! it cannot use, a bad wave sweep. Each is refused before any work, naming
//! the option, and no output directory is made.

use super::*;

/// Runs `tradeoff --scene VALID` with `args`, its output asked for in a
/// fresh folder of its own: the run and where the output would be.
fn refused(test: &str, args: &[&str]) -> (Run, PathBuf) {
    let dir = fresh_dir(test);
    let out = dir.join("tradeoff");
    let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["tradeoff", "--scene", VALID])
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("cannot run waterline: {e}"));
    (Run { dir, out: out.clone(), output }, out)
}

/// `tradeoff --methods` with a method that does not exist: a usage error
/// naming it, before any work, and no output directory.
#[test]
fn tradeoff_unknown_method() {
    let (run, out) = refused("tradeoff_unknown_method", &["--methods", "march,foo"]);
    assert_usage_error(&run, &["--methods", "foo"]);
    assert!(!out.exists(), "tradeoff made its output directory\n{}", run.context());
}

/// `tradeoff --reference-rays` that is not a square number from 1 to 256:
/// refused before any work, naming the option and what it takes, and no
/// output directory.
#[test]
fn tradeoff_reference_rays_not_a_square() {
    for rays in ["0", "15", "1024"] {
        let test = format!("tradeoff_reference_rays_{rays}");
        let (run, out) = refused(&test, &["--reference-rays", rays]);
        assert_error(&run, &[&format!("--reference-rays {rays}"), "square number from 1 to 256"]);
        assert!(!out.exists(), "tradeoff made its output directory\n{}", run.context());
    }
}

/// `tradeoff --flicker` beyond 100 frames: refused before any work, naming
/// the option and the range, and no output directory.
#[test]
fn tradeoff_flicker_too_many() {
    let (run, out) = refused("tradeoff_flicker_too_many", &["--flicker", "101"]);
    assert_error(&run, &["--flicker 101", "0..100 frames"]);
    assert!(!out.exists(), "tradeoff made its output directory\n{}", run.context());
}

/// `tradeoff --pareto-error` naming no region nor `lookup`: refused before
/// any work, naming the option and the axes it takes, and no output.
#[test]
fn tradeoff_unknown_pareto_error() {
    let (run, out) = refused("tradeoff_unknown_pareto_error", &["--pareto-error", "contact"]);
    assert_error(&run, &["--pareto-error contact", "band, shown, hidden, water"]);
    assert!(!out.exists(), "tradeoff made its output directory\n{}", run.context());
}

/// `tradeoff --fit-k` with a range it cannot use, or without viewpoints to
/// split: refused before any work, naming the option, and no output.
#[test]
fn tradeoff_bad_fit_k() {
    for (test, args, fragments) in [
        ("tradeoff_fit_k_one", &["--fit-k", "0.5", "--viewpoints", "4"][..], &["--fit-k 0.5", "LO,HI"][..]),
        ("tradeoff_fit_k_backwards", &["--fit-k", "2,1", "--viewpoints", "4"][..], &["--fit-k 2,1", "0 < LO < HI"][..]),
        ("tradeoff_fit_k_no_split", &["--fit-k", "0.1,2"][..], &["--fit-k", "--viewpoints 1", "2 or more"][..]),
    ] {
        let (run, out) = refused(test, args);
        assert_error(&run, fragments);
        assert!(!out.exists(), "tradeoff made its output directory\n{}", run.context());
    }
}

/// `tradeoff` with one bad sweep: a factor that is not positive, or two
/// sweeps at once.
#[test]
fn tradeoff_bad_wave_sweeps() {
    for (test, args, fragments) in [
        ("tradeoff_amplitude_zero", &["--amplitudes", "1,0"][..], &["--amplitudes 0", "from 0.001 to 1000"][..]),
        ("tradeoff_amplitude_tiny", &["--amplitudes", "1e-40"][..], &["--amplitudes 0.0000", "from 0.001 to 1000"][..]),
        ("tradeoff_slope_nan", &["--slopes", "NaN"][..], &["--slopes NaN", "from 0.001 to 1000"][..]),
        (
            "tradeoff_two_sweeps",
            &["--scales", "1", "--slopes", "2"][..],
            &["--scales, --amplitudes and --slopes", "give one"][..],
        ),
    ] {
        let (run, out) = refused(test, args);
        assert_error(&run, fragments);
        assert!(!out.exists(), "{test}: tradeoff made its output directory\n{}", run.context());
    }
}
