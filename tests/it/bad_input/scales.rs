//! The maps' scales (`--reflection-scale`, `--refraction-scale`): a value
//! outside 1/64..4, or NaN, is refused before a device is opened, naming the
//! option and the range, and nothing is written.

use super::*;

#[test]
fn scales_outside_the_range_are_refused() {
    for option in ["--reflection-scale", "--refraction-scale"] {
        for value in ["0", "-1", "5", "nan"] {
            let test = format!("scale_{}_{}", option.trim_start_matches("--"), value.trim_start_matches('-'));
            let run = render(&test, &["--scene", VALID, "--size", "64x48", option, value]);
            assert_error(&run, &[option, "1/64..4"]);
        }
    }
}

#[test]
fn a_scale_that_is_not_a_number_is_a_usage_error() {
    let run = render("scale_not_a_number", &["--scene", VALID, "--reflection-scale", "half"]);
    assert_usage_error(&run, &["--reflection-scale", "half"]);
}
